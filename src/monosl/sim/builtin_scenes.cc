#include "monosl/sim/builtin_scenes.h"

#include "monosl/core/error.h"

namespace monosl::sim {

const std::vector<BuiltinScene>& BuiltinScenes() {
  static const std::vector<BuiltinScene> scenes = [] {
    std::vector<BuiltinScene> all;
    for (auto family : {PanelScenes, SurfaceScenes, CalibrationScenes, SlipScenes}) {
      for (BuiltinScene& s : family()) all.push_back(std::move(s));
    }
    return all;
  }();
  return scenes;
}

const BuiltinScene& FindBuiltinScene(const std::string& name) {
  std::string known;
  for (const BuiltinScene& s : BuiltinScenes()) {
    if (s.name == name) return s;
    known += (known.empty() ? "" : ", ") + s.name;
  }
  throw Error("no built-in scene '" + name + "'; the built-in scenes are: " + known +
              " (or give a scene file, see docs/formats.md)");
}

SimulationCase BuildBuiltinScene(const std::string& name, const Sensor& sensor,
                                 const std::map<std::string, std::string>& parameters) {
  const BuiltinScene& scene = FindBuiltinScene(name);
  const ParameterValues values(name, scene.parameters, parameters);
  SimulationCase result = scene.build(sensor, values);
  result.truth["scene"] = name;
  result.truth["parameters"] = values.all();
  return result;
}

}  // namespace monosl::sim
