#pragma once

#include <nlohmann/json.hpp>
#include <set>
#include <string>

namespace monosl {

// The one reader of every structured file monosl reads (sensor files, scene
// files, the station's configuration, inspection plans): YAML (yaml-cpp) or
// JSON text as one JSON tree. JSON or YAML is told by the content, never by
// the file's name: text whose first non-blank character is '{' or '[' is
// JSON. In YAML, scalars that read as numbers become numbers,
// true/false/yes/no/on/off booleans, quoted ones stay text; OpenCV's
// "%YAML:1.0" header line is accepted, tags are dropped. Throws
// monosl::Error naming `where` for text that is not well-formed, a key given
// twice, or aliases that expand beyond a million values.
nlohmann::json ParseStructuredText(const std::string& text, const std::string& where);
bool IsJsonText(const std::string& text);

// ReadStructuredFileText then ParseStructuredText, `where` being the file's name.
nlohmann::json LoadStructuredFile(const std::string& path, const std::string& what);

// The rule for keys: a key a reader does not know is an error, never
// ignored (a misspelt key would silently leave its value at the default).
// Throws monosl::Error("<where>: unknown key '<key>' (<hint>)") for the first
// key of the map `value` outside `known`; `where` names the file and the
// map's path in it ("scene.yaml", "scene.yaml: primitives[2].material"). A
// value that is not a map passes.
void RequireKnownKeys(const nlohmann::json& value, const std::string& where, const std::set<std::string>& known,
                      const std::string& hint = "");

// The text of a structured file, checked before it is parsed: a regular
// file (`what` names it in the message) of at most kMaxStructuredBytes,
// nested at most 64 deep.
std::string ReadStructuredFileText(const std::string& path, const std::string& what);

}  // namespace monosl
