#include "monosl/core/option_check.h"

#include <cmath>
#include <cstdio>

#include "monosl/core/error.h"

namespace monosl {

std::string FormatNumber(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.6g", value);
  return text;
}

void OptionCheck::Range(std::string_view field, double value, double lo, double hi, std::string_view unit) const {
  if (value >= lo && value <= hi) return;
  std::string rule = FormatNumber(lo);
  rule.append("…").append(FormatNumber(hi));
  if (!unit.empty()) rule.append(" ").append(unit);
  Fail(field, rule, FormatNumber(value));
}

void OptionCheck::Rule(bool ok, std::string_view field, double value, std::string_view rule) const {
  if (!ok) Fail(field, rule, FormatNumber(value));
}

void OptionCheck::Rule(bool ok, std::string_view field, std::string_view rule) const {
  if (!ok) Fail(field, rule, "");
}

void OptionCheck::Fail(std::string_view field, std::string_view rule, const std::string& got) const {
  std::string message = owner_;
  message.append(": ").append(field).append(" must be ").append(rule);
  if (!got.empty()) message.append(", got ").append(got);
  throw Error(message);
}

}  // namespace monosl
