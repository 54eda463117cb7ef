#include "monosl/sim/scene_parameters.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "monosl/core/error.h"
#include "monosl/core/number_parsing.h"
#include "monosl/sim/scene.h"

namespace monosl::sim {

constexpr double kLargestParameter = 1e6;

ParameterValues::ParameterValues(const std::string& scene, const std::vector<SceneParameter>& table,
                                 const std::map<std::string, std::string>& overrides)
    : scene_(scene) {
  for (const SceneParameter& p : table) values_[p.name] = p.default_value;
  for (const auto& [name, value] : overrides) {
    if (!values_.count(name)) {
      std::string known;
      for (const SceneParameter& p : table) known += (known.empty() ? "" : ", ") + p.name;
      throw Error("scene " + scene + " has no parameter '" + name + "'; its parameters are: " + known);
    }
    values_[name] = value;
  }
}

const std::string& ParameterValues::Raw(const std::string& name) const {
  const auto it = values_.find(name);
  if (it == values_.end()) throw Error("scene " + scene_ + ": internal: no parameter " + name);
  return it->second;
}

double ParameterValues::Number(const std::string& name) const {
  const std::string& text = Raw(name);
  const std::optional<double> value = TryParseNumber(text);
  if (!value) throw Error("scene " + scene_ + ": --" + name + " must be a number, got '" + text + "'");
  // Lengths in mm, angles in degrees, counts: nothing a scene holds is larger.
  if (std::abs(*value) > kLargestParameter) {
    throw Error("scene " + scene_ + ": --" + name + " must lie within ±" + std::to_string(static_cast<int>(kLargestParameter)) + ", got " + text);
  }
  return *value;
}

int ParameterValues::Integer(const std::string& name) const {
  const double value = Number(name);
  if (value != std::floor(value)) throw Error("scene " + scene_ + ": --" + name + " must be a whole number, got " + Raw(name));
  return static_cast<int>(value);
}

std::string ParameterValues::Text(const std::string& name) const { return Raw(name); }

std::vector<double> ParameterValues::Numbers(const std::string& name) const {
  std::vector<double> out;
  std::stringstream stream(Raw(name));
  std::string item;
  while (std::getline(stream, item, ',')) {
    const std::optional<double> value = TryParseNumber(item);
    if (!value || std::abs(*value) > kLargestParameter) {
      throw Error("scene " + scene_ + ": --" + name + " must be comma-separated numbers within ±" +
                  std::to_string(static_cast<int>(kLargestParameter)) + ", got '" + Raw(name) + "'");
    }
    out.push_back(*value);
  }
  return out;
}

std::pair<double, double> ParameterValues::Pair(const std::string& name) const {
  const std::string& text = Raw(name);
  const auto x = text.find_first_of("xX×");
  if (x != std::string::npos) {
    const size_t second = text.find_first_not_of("xX×\xc3\x97", x);
    const std::optional<double> p = TryParseNumber(text.substr(0, x));
    const std::optional<double> q = second == std::string::npos ? std::nullopt : TryParseNumber(text.substr(second));
    if (p && q && std::abs(*p) <= kLargestParameter && std::abs(*q) <= kLargestParameter) return {*p, *q};
  }
  throw Error("scene " + scene_ + ": --" + name + " must be two numbers as AxB (e.g. 30x20), got '" + text + "'");
}

bool ParameterValues::Flag(const std::string& name) const {
  const std::string& v = Raw(name);
  if (v == "true" || v == "yes" || v == "on" || v == "1") return true;
  if (v == "false" || v == "no" || v == "off" || v == "0") return false;
  throw Error("scene " + scene_ + ": --" + name + " must be on or off, got '" + v + "'");
}

std::vector<SceneParameter> WithLighting(std::vector<SceneParameter> own, const std::string& ambient) {
  own.push_back({"ambient", ambient, "ambient (room) light level on a white surface, 0…1"});
  own.push_back({"ambient_colour", "1,1,1", "colour of the room light (r,g,b, each 0…1; 1,0.85,0.7 is a warm lamp)"});
  return own;
}

void ApplyLighting(const ParameterValues& values, Scene* scene) {
  const double ambient = values.Number("ambient");
  if (ambient < 0.0 || ambient > 1.0) throw Error("--ambient must be 0…1, got " + values.Text("ambient"));
  const std::vector<double> colour = values.Numbers("ambient_colour");
  if (colour.size() != 3 || *std::min_element(colour.begin(), colour.end()) < 0.0 || *std::max_element(colour.begin(), colour.end()) > 1.0) {
    throw Error("--ambient_colour must be three numbers r,g,b in 0…1, got '" + values.Text("ambient_colour") + "'");
  }
  scene->ambient = ambient;
  scene->ambient_colour = Eigen::Vector3d(colour[0], colour[1], colour[2]);
}

}  // namespace monosl::sim
