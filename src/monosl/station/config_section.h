#pragma once

#include <nlohmann/json.hpp>
#include <set>
#include <string>

#include "monosl/core/error.h"

namespace monosl::station {

// One object of a file the station reads (its configuration, a plan), read
// key by key; keys it does not know are refused by core's RequireKnownKeys.
// Messages name `where` (the file and the object's path in it) and the key.
class ConfigSection {
 public:
  // Throws monosl::Error when `value` is not an object or has a key outside `known`.
  ConfigSection(const nlohmann::json& value, std::string where, const std::set<std::string>& known);
  bool Has(const std::string& key) const { return value_.contains(key); }
  const nlohmann::json& Raw(const std::string& key) const { return value_.at(key); }
  std::string Where(const std::string& key) const { return where_ + "." + key; }

  std::string Text(const std::string& key, const std::string& fallback) const;
  double Number(const std::string& key, double fallback) const;  // finite
  int Integer(const std::string& key, int fallback) const;       // whole, |v| ≤ 1e9
  // An option enum's value by its name (the enum's FromString); the message names the key.
  template <typename Enum>
  Enum Named(const std::string& key, Enum fallback, Enum (*from_string)(const std::string&)) const {
    if (!Has(key)) return fallback;
    const std::string name = Text(key, "");
    try {
      return from_string(name);
    } catch (const std::exception& e) {
      throw Error(Where(key) + ": " + e.what());
    }
  }

 private:
  const nlohmann::json& value_;
  std::string where_;
};

// 1…32 of a-z, 0-9, _ and -: names that go into URLs, topics and files.
bool IsPlainName(const std::string& name, size_t longest = 32);

}  // namespace monosl::station
