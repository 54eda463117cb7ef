#include "monosl/station/iso_time.h"

#include <cstdio>
#include <ctime>

#include "monosl/core/error.h"

namespace monosl::station {

std::string IsoTime(int64_t time_ms) {
  const std::time_t seconds = static_cast<std::time_t>(time_ms / 1000);
  std::tm utc{};
  gmtime_r(&seconds, &utc);
  char text[40];
  const size_t n = std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%S", &utc);
  std::snprintf(text + n, sizeof text - n, ".%03dZ", static_cast<int>(time_ms % 1000));
  return text;
}

int64_t ParseIsoTime(const std::string& text) {
  std::tm t{};
  int ms = 0;
  char zone = 0;
  const int read = std::sscanf(text.c_str(), "%4d-%2d-%2dT%2d:%2d:%2d.%3d%c", &t.tm_year, &t.tm_mon, &t.tm_mday, &t.tm_hour, &t.tm_min,
                               &t.tm_sec, &ms, &zone);
  const bool whole_seconds = read == 6 || (read == 7 && text.back() != 'Z');
  if (read < 6 || (read == 7 && !whole_seconds) || t.tm_mon < 1 || t.tm_mon > 12 || t.tm_mday < 1 || t.tm_mday > 31) {
    throw Error("since must be a UTC time like 2026-12-16T10:00:00Z, got '" + text + "'");
  }
  if (read == 7) ms = 0;
  t.tm_year -= 1900;
  t.tm_mon -= 1;
  return static_cast<int64_t>(timegm(&t)) * 1000 + ms;
}

}  // namespace monosl::station
