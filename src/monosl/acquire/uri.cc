#include "monosl/acquire/uri.h"

#include <algorithm>

#include "monosl/core/error.h"

namespace monosl::acquire {

SourceUri ParseSourceUri(const std::string& scheme, const std::string& text) {
  SourceUri uri;
  const size_t query = text.find('?');
  uri.name = text.substr(0, query);
  if (query == std::string::npos) return uri;
  const std::string rest = text.substr(query + 1);
  size_t start = 0;
  while (start <= rest.size()) {
    const size_t end = std::min(rest.find('&', start), rest.size());
    const std::string pair = rest.substr(start, end - start);
    const size_t equals = pair.find('=');
    if (equals == std::string::npos || equals == 0) {
      throw Error(scheme + ":" + text + ": settings are key=value pairs joined by &, got '" + pair + "'");
    }
    const std::string key = pair.substr(0, equals);
    if (uri.settings.count(key)) throw Error(scheme + ":" + text + ": the setting " + key + " is given twice");
    uri.settings[key] = pair.substr(equals + 1);
    start = end + 1;
  }
  return uri;
}

}  // namespace monosl::acquire
