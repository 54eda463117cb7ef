#pragma once

#include <string>
#include <string_view>

namespace monosl {

// A number as messages show it: six significant digits, no trailing zeros ("5000", "1e+308").
std::string FormatNumber(double value);

// The one way every Options::Check() states its rules. Each failed rule
// throws monosl::Error "<owner>: <field> must be <rule>, got <value>", so a
// message always names the field, its allowed range and what it was given.
//
//   OptionCheck check("stripe options");
//   check.Range("max_jump_px", max_jump_px, 0.5, 50, "px");
//   check.Rule(alternative_margin >= range_margin, "alternative_margin", alternative_margin, "≥ range_margin");
class OptionCheck {
 public:
  explicit OptionCheck(std::string owner) : owner_(std::move(owner)) {}

  // lo ≤ value ≤ hi; NaN never passes.
  void Range(std::string_view field, double value, double lo, double hi, std::string_view unit = {}) const;
  // A rule the closed range cannot say (open ends, "0 or …", relations between fields).
  void Rule(bool ok, std::string_view field, double value, std::string_view rule) const;
  // A rule on something that is not one number (a vector, a choice).
  void Rule(bool ok, std::string_view field, std::string_view rule) const;

 private:
  [[noreturn]] void Fail(std::string_view field, std::string_view rule, const std::string& got) const;
  std::string owner_;
};

}  // namespace monosl
