#pragma once

#include <nlohmann/json.hpp>
#include <string>

namespace monosl {

// Parses JSON text, refusing what a plain parse lets through: a key given
// twice in one object (one copy would silently win). Throws monosl::Error
// naming `where`, the problem and, for a repeated key, the key.
nlohmann::json ParseJsonText(const std::string& text, const std::string& where);

}  // namespace monosl
