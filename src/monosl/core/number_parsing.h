#pragma once

#include <optional>
#include <string>
#include <vector>

namespace monosl {

// The whole text as one finite number, or nothing.
std::optional<double> TryParseNumber(const std::string& text);

// Strict parsing of numbers written by people: the whole text must be one
// finite number (no trailing characters, no "nan", no "inf"). Throws
// monosl::Error with "<what>: '<text>' is not a number".
double ParseNumber(const std::string& text, const std::string& what);

// The same for an integer (no fraction, within the range of int).
int ParseInteger(const std::string& text, const std::string& what);

// Comma-separated numbers; `count` 0 accepts any count, otherwise exactly `count`.
std::vector<double> ParseNumberList(const std::string& text, const std::string& what, size_t count = 0);

}  // namespace monosl
