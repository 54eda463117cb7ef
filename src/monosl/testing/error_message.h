#pragma once

#include <functional>
#include <string>

#include "monosl/core/error.h"

namespace monosl::testing {

// The message of the monosl::Error that `f` throws; empty when it throws none.
inline std::string ErrorMessageOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

}  // namespace monosl::testing
