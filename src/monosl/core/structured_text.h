#pragma once

#include <nlohmann/json.hpp>
#include <string>

namespace monosl {

// YAML (yaml-cpp) or JSON text as one JSON tree, for every structured file
// monosl reads (sensor files, scene files). Scalars that read as numbers
// become numbers, true/false/yes/no/on/off booleans, quoted ones stay text.
// OpenCV's "%YAML:1.0" header line is accepted, tags are dropped. Throws
// monosl::Error naming `where` for text that is not well-formed, a key
// given twice, or aliases that expand beyond a million values.
nlohmann::json ParseStructuredText(const std::string& text, const std::string& where, bool json);

// The text of a structured file, checked before it is parsed: a regular
// file (`what` names it in the message) of at most kMaxStructuredBytes,
// nested at most 64 deep.
std::string ReadStructuredFileText(const std::string& path, const std::string& what);

}  // namespace monosl
