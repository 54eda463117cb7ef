#pragma once

// The names of an option enum's values, read and written in one place: each
// enum keeps a table of them beside it, and every front end (command line,
// station, Python) reads names through it, so that a wrong name gets one
// message everywhere: "stripe direction must be across or down, got 'sideways'".
#include <initializer_list>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace monosl {

template <typename Enum>
struct EnumName {
  Enum value;
  const char* name;
};

// "a", "a or b", "a, b or c".
std::string OneOf(const std::vector<std::string_view>& names);
// Throws monosl::Error("<what> must be <names>, got '<given>'").
[[noreturn]] void ThrowNotOneOf(std::string_view what, const std::vector<std::string_view>& names, std::string_view given);

// The name of `value` in `names`; "?" for a value not in the table.
template <typename Enum>
const char* NameOf(std::initializer_list<EnumName<Enum>> names, Enum value) {
  for (const EnumName<Enum>& n : names)
    if (n.value == value) return n.name;
  return "?";
}

// The value named `given` in `names` or in `aliases` (other spellings
// accepted but not offered), if any.
template <typename Enum>
std::optional<Enum> FindValue(std::initializer_list<EnumName<Enum>> names, std::string_view given,
                              std::initializer_list<EnumName<Enum>> aliases = {}) {
  for (const auto& table : {names, aliases})
    for (const EnumName<Enum>& n : table)
      if (given == n.name) return n.value;
  return std::nullopt;
}

// The names offered, in the table's order.
template <typename Enum>
std::vector<std::string_view> NamesOf(std::initializer_list<EnumName<Enum>> names) {
  std::vector<std::string_view> offered;
  for (const EnumName<Enum>& n : names) offered.push_back(n.name);
  return offered;
}

// The value named `given`; throws with the one message when there is none.
template <typename Enum>
Enum ValueNamed(std::initializer_list<EnumName<Enum>> names, std::string_view what, std::string_view given,
                std::initializer_list<EnumName<Enum>> aliases = {}) {
  if (const std::optional<Enum> value = FindValue(names, given, aliases)) return *value;
  ThrowNotOneOf(what, NamesOf(names), given);
}

}  // namespace monosl
