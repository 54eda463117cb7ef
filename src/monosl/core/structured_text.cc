#include "monosl/core/structured_text.h"

#include <yaml-cpp/yaml.h>

#include <cctype>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <optional>

#include "monosl/core/error.h"
#include "monosl/core/file_checks.h"
#include "monosl/core/json_parsing.h"
#include "monosl/core/number_parsing.h"

namespace monosl {
namespace {

using nlohmann::json;

// Aliases may repeat a subtree many times ("billion laughs"): the
// conversion stops at this many values.
constexpr size_t kMaxYamlValues = 1000000;

json YamlToJson(const YAML::Node& node, const std::string& where, size_t* budget) {
  if ((*budget)-- == 0) throw Error(where + ": expands to more than a million values (YAML aliases?)");
  switch (node.Type()) {
    case YAML::NodeType::Null:
      return nullptr;
    case YAML::NodeType::Scalar: {
      const std::string& s = node.Scalar();
      if (node.Tag() == "!") return s;  // quoted
      if (s == "true" || s == "yes" || s == "on") return true;
      if (s == "false" || s == "no" || s == "off") return false;
      // YAML's (and OpenCV's) special floats, in any case; the readers refuse them where a finite number belongs.
      std::string lower = s;
      for (char& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
      if (lower == ".nan") return std::numeric_limits<double>::quiet_NaN();
      if (lower == ".inf" || lower == "+.inf") return std::numeric_limits<double>::infinity();
      if (lower == "-.inf") return -std::numeric_limits<double>::infinity();
      if (const std::optional<double> value = TryParseNumber(s)) return *value;
      return s;
    }
    case YAML::NodeType::Sequence: {
      json a = json::array();
      for (const auto& item : node) a.push_back(YamlToJson(item, where, budget));
      return a;
    }
    case YAML::NodeType::Map: {
      json o = json::object();
      for (const auto& item : node) {
        if (!item.first.IsScalar()) throw Error(where + ": a map key must be a plain name");
        const std::string key = item.first.Scalar();
        if (o.contains(key)) throw Error(where + ": the key '" + key + "' appears twice in one map");
        o[key] = YamlToJson(item.second, where, budget);
      }
      return o;
    }
    default:
      return nullptr;
  }
}

}  // namespace

bool IsJsonText(const std::string& text) {
  const size_t first = text.find_first_not_of(" \t\r\n");
  return first != std::string::npos && (text[first] == '{' || text[first] == '[');
}

json ParseStructuredText(const std::string& text, const std::string& where) {
  if (IsJsonText(text)) return ParseJsonText(text, where);
  std::string yaml = text;
  // OpenCV's header is YAML 1.0 syntax ("%YAML:1.0") that yaml-cpp does not know.
  if (yaml.rfind("%YAML:", 0) == 0) yaml.erase(0, std::min(yaml.find('\n'), yaml.size()));
  try {
    size_t budget = kMaxYamlValues;
    return YamlToJson(YAML::Load(yaml), where, &budget);
  } catch (const YAML::Exception& e) {
    throw Error(where + ": not valid YAML (" + e.msg + " at line " + std::to_string(e.mark.line + 1) + ")");
  }
}

std::string ReadStructuredFileText(const std::string& path, const std::string& what) {
  RequireInputFile(path, what, kMaxStructuredBytes);
  std::ifstream in(path, std::ios::binary);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (!in.good() && !in.eof()) throw Error(path + ": cannot read the " + what);
  RequireShallowText(text, std::filesystem::path(path).filename().string());
  return text;
}

json LoadStructuredFile(const std::string& path, const std::string& what) {
  return ParseStructuredText(ReadStructuredFileText(path, what), std::filesystem::path(path).filename().string());
}

void RequireKnownKeys(const json& value, const std::string& where, const std::set<std::string>& known, const std::string& hint) {
  if (!value.is_object()) return;
  for (const auto& item : value.items()) {
    if (!known.count(item.key())) throw Error(where + ": unknown key '" + item.key() + "'" + (hint.empty() ? "" : " (" + hint + ")"));
  }
}

}  // namespace monosl
