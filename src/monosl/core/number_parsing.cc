#include "monosl/core/number_parsing.h"

#include <cerrno>
#include <climits>
#include <cmath>
#include <cstdlib>
#include <sstream>

#include "monosl/core/error.h"

namespace monosl {
namespace {

std::string Trimmed(const std::string& text) {
  const size_t first = text.find_first_not_of(" \t");
  if (first == std::string::npos) return "";
  return text.substr(first, text.find_last_not_of(" \t") - first + 1);
}

}  // namespace

std::optional<double> TryParseNumber(const std::string& text) {
  const std::string t = Trimmed(text);
  if (t.empty()) return std::nullopt;
  errno = 0;
  char* end = nullptr;
  const double value = std::strtod(t.c_str(), &end);
  if (end != t.c_str() + t.size() || errno == ERANGE || !std::isfinite(value)) return std::nullopt;
  return value;
}

double ParseNumber(const std::string& text, const std::string& what) {
  if (const std::optional<double> value = TryParseNumber(text)) return *value;
  throw Error(what + ": '" + text + "' is not a number");
}

int ParseInteger(const std::string& text, const std::string& what) {
  const std::string t = Trimmed(text);
  if (!t.empty()) {
    errno = 0;
    char* end = nullptr;
    const long value = std::strtol(t.c_str(), &end, 10);
    if (end == t.c_str() + t.size() && errno != ERANGE && value >= INT_MIN && value <= INT_MAX) return static_cast<int>(value);
  }
  throw Error(what + ": '" + text + "' is not a whole number");
}

std::vector<double> ParseNumberList(const std::string& text, const std::string& what, size_t count) {
  std::vector<double> values;
  std::stringstream stream(text);
  std::string item;
  while (std::getline(stream, item, ',')) values.push_back(ParseNumber(item, what));
  if (!text.empty() && text.back() == ',') throw Error(what + ": '" + text + "' ends with a comma");
  if (count > 0 && values.size() != count) {
    throw Error(what + ": expected " + std::to_string(count) + " comma-separated numbers, got '" + text + "'");
  }
  if (values.empty()) throw Error(what + ": expected comma-separated numbers, got nothing");
  return values;
}

}  // namespace monosl
