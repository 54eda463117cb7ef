#pragma once

#include <map>
#include <string>
#include <vector>

namespace monosl::sim {

// A named parameter of a built-in scene, with its default and a help line.
struct SceneParameter {
  std::string name;
  std::string default_value;
  std::string help;
};

// Parameter values for one build: the defaults overridden by the user's
// choices. Unknown names and unparsable values throw monosl::Error.
class ParameterValues {
 public:
  ParameterValues(const std::string& scene, const std::vector<SceneParameter>& table,
                  const std::map<std::string, std::string>& overrides);

  double Number(const std::string& name) const;
  int Integer(const std::string& name) const;
  std::string Text(const std::string& name) const;
  std::vector<double> Numbers(const std::string& name) const;  // comma-separated
  // "9x6" → {9, 6}
  std::pair<double, double> Pair(const std::string& name) const;
  bool Flag(const std::string& name) const;  // true/false/yes/no/on/off/1/0
  const std::map<std::string, std::string>& all() const { return values_; }

 private:
  const std::string& Raw(const std::string& name) const;
  std::string scene_;
  std::map<std::string, std::string> values_;
};

// A scene's own parameters followed by the room light every 3D scene takes:
// `ambient` (level on a white surface) and `ambient_colour` (r,g,b, e.g.
// 1,0.85,0.7 for warm lamps); ApplyLighting sets them on the scene.
std::vector<SceneParameter> WithLighting(std::vector<SceneParameter> own, const std::string& ambient = "0.15");
struct Scene;
void ApplyLighting(const ParameterValues& values, Scene* scene);

}  // namespace monosl::sim
