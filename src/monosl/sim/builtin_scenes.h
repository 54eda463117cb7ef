#pragma once

#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "monosl/core/sensor.h"
#include "monosl/sim/scene.h"
#include "monosl/sim/scene_parameters.h"

namespace monosl::sim {

// One image (or laser-on/laser-off pair) of a simulation.
struct SimView {
  std::string name = "image";  // file stem
  Scene scene;
  bool laser_on = true;
  bool laser_off_image = false;  // also render the same view with the laser off
  nlohmann::json truth = nlohmann::json::object();  // what is true of this view (target pose …)
};

// What a built-in scene renders, and the answers a measurement should find.
struct SimulationCase {
  std::vector<SimView> views;
  nlohmann::json truth = nlohmann::json::object();
};

struct BuiltinScene {
  std::string name;
  std::string summary;
  std::vector<SceneParameter> parameters;
  std::function<SimulationCase(const Sensor&, const ParameterValues&)> build;
};

const std::vector<BuiltinScene>& BuiltinScenes();
// Throws monosl::Error listing the known scenes if there is no such scene.
const BuiltinScene& FindBuiltinScene(const std::string& name);
SimulationCase BuildBuiltinScene(const std::string& name, const Sensor& sensor,
                                 const std::map<std::string, std::string>& parameters = {});

// Scene families, each in its own file.
std::vector<BuiltinScene> PanelScenes();        // gapflush, sample_pattern
std::vector<BuiltinScene> SurfaceScenes();      // plane, steps, boxes
std::vector<BuiltinScene> CalibrationScenes();  // calib_rectangle, calib_chessboard
std::vector<BuiltinScene> SlipScenes();         // slip_sequence

}  // namespace monosl::sim
