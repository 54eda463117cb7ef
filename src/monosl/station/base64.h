#pragma once

#include <string>

namespace monosl::station {

// RFC 4648 base64 of `bytes`, with padding (for data: URLs).
std::string Base64(const std::string& bytes);

}  // namespace monosl::station
