#include "monosl/station/config_section.h"

#include <cmath>

#include "monosl/core/error.h"
#include "monosl/core/structured_text.h"

namespace monosl::station {

ConfigSection::ConfigSection(const nlohmann::json& value, std::string where, const std::set<std::string>& known)
    : value_(value), where_(std::move(where)) {
  if (!value_.is_object()) throw Error(where_ + " must be a map of keys to values");
  RequireKnownKeys(value_, where_, known, "see docs/station.md");
}

std::string ConfigSection::Text(const std::string& key, const std::string& fallback) const {
  if (!Has(key)) return fallback;
  if (!value_[key].is_string()) throw Error(Where(key) + " must be text");
  return value_[key].get<std::string>();
}

double ConfigSection::Number(const std::string& key, double fallback) const {
  if (!Has(key)) return fallback;
  if (!value_[key].is_number()) throw Error(Where(key) + " must be a number");
  const double v = value_[key].get<double>();
  if (!std::isfinite(v)) throw Error(Where(key) + " must be finite");
  return v;
}

int ConfigSection::Integer(const std::string& key, int fallback) const {
  const double v = Number(key, fallback);
  if (v != std::floor(v) || std::abs(v) > 1e9) throw Error(Where(key) + " must be a whole number, got " + value_[key].dump());
  return static_cast<int>(v);
}

bool IsPlainName(const std::string& name, size_t longest) {
  if (name.empty() || name.size() > longest) return false;
  for (char c : name) {
    if (!(std::islower(static_cast<unsigned char>(c)) || std::isdigit(static_cast<unsigned char>(c)) || c == '_' || c == '-')) return false;
  }
  return true;
}

}  // namespace monosl::station
