#pragma once

#include <stdexcept>
#include <string>

namespace monosl {

// The exception every monosl library function throws for bad input. The
// message says what is wrong and, where it can, what to do about it.
class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message) : std::runtime_error(message) {}
};

}  // namespace monosl
