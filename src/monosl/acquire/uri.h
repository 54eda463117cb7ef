#pragma once

#include <map>
#include <string>

namespace monosl::acquire {

// "name?key=value&key=value": the name and the settings. Throws
// monosl::Error (naming `scheme`) for a pair without '=' or a key given twice.
struct SourceUri {
  std::string name;
  std::map<std::string, std::string> settings;
};
SourceUri ParseSourceUri(const std::string& scheme, const std::string& text);

}  // namespace monosl::acquire
