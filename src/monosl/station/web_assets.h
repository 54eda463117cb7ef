#pragma once

#include <string_view>

namespace monosl::station {

// A file of the station's web page, built into the program (web/).
struct WebAsset {
  std::string_view name;  // "index.html", "app.js" …
  std::string_view content_type;
  std::string_view content;
};

// The asset called `name`, or nullptr.
const WebAsset* FindWebAsset(std::string_view name);

}  // namespace monosl::station
