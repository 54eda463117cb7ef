#include "monosl/station/iso_time.h"

#include <cctype>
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

// YYYY-MM-DDTHH:MM:SS, a fraction of a second if wanted, then Z or the
// offset from UTC (+05:00): the whole text, every field in its range.
int64_t ParseIsoTime(const std::string& text) {
  auto fail = [&text]() -> int64_t {
    throw Error("since must be a time with its zone, like 2026-12-16T10:00:00Z (UTC) or 2026-12-16T15:00:00+05:00, got '" + text + "'");
  };
  size_t at = 0;
  auto digits = [&](size_t n) {
    int value = 0;
    for (size_t i = 0; i < n; ++i, ++at) {
      if (at >= text.size() || !std::isdigit(static_cast<unsigned char>(text[at]))) fail();
      value = value * 10 + (text[at] - '0');
    }
    return value;
  };
  auto expect = [&](char c) {
    if (at >= text.size() || text[at] != c) fail();
    ++at;
  };
  std::tm t{};
  t.tm_year = digits(4);
  expect('-');
  t.tm_mon = digits(2);
  expect('-');
  t.tm_mday = digits(2);
  expect('T');
  t.tm_hour = digits(2);
  expect(':');
  t.tm_min = digits(2);
  expect(':');
  t.tm_sec = digits(2);
  int ms = 0;
  if (at < text.size() && text[at] == '.') {
    ++at;
    int places = 0;
    for (; at < text.size() && std::isdigit(static_cast<unsigned char>(text[at])); ++at, ++places) {
      if (places < 3) ms = ms * 10 + (text[at] - '0');
    }
    if (places == 0) fail();
    for (; places < 3; ++places) ms *= 10;
  }
  int offset_min = 0;
  if (at < text.size() && text[at] == 'Z') {
    ++at;
  } else if (at < text.size() && (text[at] == '+' || text[at] == '-')) {
    const int sign = text[at++] == '-' ? -1 : 1;
    const int hours = digits(2);
    expect(':');
    const int minutes = digits(2);
    if (hours > 14 || minutes > 59) fail();
    offset_min = sign * (hours * 60 + minutes);
  } else {
    fail();
  }
  if (at != text.size() || t.tm_mon < 1 || t.tm_mon > 12 || t.tm_mday < 1 || t.tm_hour > 23 || t.tm_min > 59 || t.tm_sec > 59) fail();
  const int year = t.tm_year, month = t.tm_mon, day = t.tm_mday;
  t.tm_year -= 1900;
  t.tm_mon -= 1;
  const std::time_t seconds = timegm(&t);
  if (t.tm_year + 1900 != year || t.tm_mon + 1 != month || t.tm_mday != day) fail();  // 31 April became 1 May
  return static_cast<int64_t>(seconds) * 1000 + ms - int64_t{offset_min} * 60000;
}

}  // namespace monosl::station
