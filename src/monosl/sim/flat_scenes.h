#pragma once

#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "monosl/sim/scene_parameters.h"

namespace monosl::sim {

// Rendered 2D images and their truth (circle detection and tracking).
struct FlatSimulation {
  std::vector<std::string> names;  // file stems
  std::vector<cv::Mat> images;     // 8-bit BGR
  nlohmann::json truth = nlohmann::json::object();
};

struct FlatScene {
  std::string name;
  std::string summary;
  std::vector<SceneParameter> parameters;
  std::function<FlatSimulation(const ParameterValues&, uint64_t seed)> build;
};

// `circles` (a still image of known circles among clutter and occluders)
// and `ball_sequence` (a coloured disc moving over clutter, with
// occlusions, an illumination change and a viewpoint change).
const std::vector<FlatScene>& FlatScenes();
bool IsFlatScene(const std::string& name);
// Throws monosl::Error for an unknown scene or bad parameters.
FlatSimulation BuildFlatScene(const std::string& name, const std::map<std::string, std::string>& parameters, uint64_t seed);

// Writes <name>.png per image and truth.json (scene, parameters, seed and
// the truth) to `folder`; returns the files written.
std::vector<std::string> WriteFlatSimulation(const std::string& folder, const std::string& scene,
                                             const std::map<std::string, std::string>& parameters,
                                             const FlatSimulation& simulation, uint64_t seed);

}  // namespace monosl::sim
