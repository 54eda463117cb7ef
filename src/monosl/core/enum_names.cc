#include "monosl/core/enum_names.h"

#include "monosl/core/error.h"

namespace monosl {

std::string OneOf(const std::vector<std::string_view>& names) {
  std::string text;
  for (size_t i = 0; i < names.size(); ++i) {
    if (i > 0) text += i + 1 == names.size() ? " or " : ", ";
    text += names[i];
  }
  return text;
}

void ThrowNotOneOf(std::string_view what, const std::vector<std::string_view>& names, std::string_view given) {
  throw Error(std::string(what) + " must be " + OneOf(names) + ", got '" + std::string(given) + "'");
}

}  // namespace monosl
