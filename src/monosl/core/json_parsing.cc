#include "monosl/core/json_parsing.h"

#include <set>
#include <vector>

#include "monosl/core/error.h"

namespace monosl {

nlohmann::json ParseJsonText(const std::string& text, const std::string& where) {
  using Event = nlohmann::json::parse_event_t;
  std::vector<std::set<std::string>> keys;  // of each object being read
  std::string repeated;
  auto check = [&](int, Event event, nlohmann::json& parsed) {
    if (event == Event::object_start) keys.emplace_back();
    if (event == Event::object_end && !keys.empty()) keys.pop_back();
    if (event == Event::key && !keys.empty() && !keys.back().insert(parsed.get<std::string>()).second && repeated.empty()) {
      repeated = parsed.get<std::string>();
    }
    return true;
  };
  nlohmann::json value;
  try {
    value = nlohmann::json::parse(text, check);
  } catch (const nlohmann::json::exception& e) {
    throw Error(where + ": not valid JSON (" + std::string(e.what()) + ")");
  }
  if (!repeated.empty()) throw Error(where + ": the key " + repeated + " appears twice in one object; keep one");
  return value;
}

}  // namespace monosl
