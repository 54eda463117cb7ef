#pragma once

#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "monosl/core/sensor.h"
#include "monosl/sim/builtin_scenes.h"
#include "monosl/sim/renderer.h"
#include "monosl/sim/stripe_truth.h"

namespace monosl::sim {

// The true stripes as JSON: per piece its plane, primitive names, ends and
// points (pixel and laser frame) every `spacing_px` pixels along it.
nlohmann::json StripesJson(const std::vector<TruthPiece>& pieces, const Scene& scene, double spacing_px = 4.0);

struct RenderedView {
  std::string name;
  RenderedFrame frame;
  std::vector<TruthPiece> stripes;
};

// Renders every view of a simulation; view k uses seed + k.
std::vector<RenderedView> RenderSimulation(const Sensor& sensor, const SimulationCase& simulation,
                                           const RenderOptions& options, uint64_t seed,
                                           const std::function<void(int done, int total)>& progress = {});

// truth.json's content: the simulation's truth, the render options and seed,
// and per view its truth, image file names and true stripes.
nlohmann::json SimulationTruth(const SimulationCase& simulation, const std::vector<RenderedView>& views,
                               const RenderOptions& options, uint64_t seed);

// Writes a rendered simulation to a folder: <view>.png (and <view>_off.png),
// truth.json and the sensor.yaml it was rendered with. Returns the files written.
std::vector<std::string> WriteSimulation(const std::string& folder, const Sensor& sensor,
                                         const SimulationCase& simulation, const std::vector<RenderedView>& views,
                                         const RenderOptions& options, uint64_t seed);

}  // namespace monosl::sim
