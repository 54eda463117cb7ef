#include "monosl/acquire/sim_source.h"

#include <filesystem>

#include "monosl/acquire/uri.h"
#include "monosl/core/error.h"
#include "monosl/core/number_parsing.h"
#include "monosl/core/sensor_design.h"
#include "monosl/core/sensor_file.h"
#include "monosl/sim/builtin_scenes.h"
#include "monosl/sim/renderer.h"

namespace monosl::acquire {
namespace {

class Simulation : public FrameSource {
 public:
  explicit Simulation(const SourceUri& uri) : scene_(uri.name), parameters_(uri.settings) {
    const sim::BuiltinScene& scene = sim::FindBuiltinScene(scene_);  // throws, listing the scenes, for an unknown one
    auto has = [&](const std::string& name) {
      for (const auto& p : scene.parameters) {
        if (p.name == name) return true;
      }
      return false;
    };
    const std::string sensor = Take("sensor", "thesis");
    sensor_ = std::filesystem::is_regular_file(sensor) || !IsBuiltinSensor(sensor) ? LoadSensor(sensor) : BuiltinSensor(sensor);
    // A scene with frames of its own (a sequence, a scan) is given them.
    frames_ = has("frames") ? 0 : ParseInteger(Take("frames", "10"), "sim setting frames");
    if (!has("frames") && (frames_ < 1 || frames_ > 100000)) throw Error("sim setting frames must be 1…100000, got " + std::to_string(frames_));
    const bool sweep_given = parameters_.count("sweep") > 0;
    sweep_mm_ = ParseNumber(Take("sweep", "10"), "sim setting sweep");
    if (!(std::abs(sweep_mm_) <= 1000)) throw Error("sim setting sweep must be within ±1000 mm");
    options_.camera.supersampling = ParseInteger(Take("supersampling", "1"), "sim setting supersampling");
    seed_ = static_cast<uint64_t>(ParseInteger(Take("seed", "1"), "sim setting seed"));
    options_.Check();
    const sim::SimulationCase first = sim::BuildBuiltinScene(scene_, sensor_, parameters_);
    views_ = first.views.size() > 1 ? static_cast<int>(first.views.size()) : 0;
    if (views_ > 0) {
      frames_ = views_;
      many_ = first;
    } else if (has("frames")) {
      if (sweep_given) throw Error("sim: the scene " + scene_ + " moves by its own frames= setting; leave out sweep");
      frames_ = 1;
      sweep_mm_ = 0;
    } else if (sweep_mm_ != 0) {
      if (!has("offset_y")) throw Error("sim: the scene " + scene_ + " cannot move (it has no offset_y); give sweep=0");
      base_offset_ = parameters_.count("offset_y") ? ParseNumber(parameters_["offset_y"], "sim setting offset_y") : 0.0;
    }
  }

  bool Next(Frame* frame) override {
    if (next_ >= frames_) return false;
    *frame = Frame{};
    const sim::SimView* view = nullptr;
    sim::SimulationCase one;
    if (views_ > 0) {
      view = &many_.views[next_];
    } else {
      std::map<std::string, std::string> p = parameters_;
      if (sweep_mm_ != 0) {
        const double share = frames_ > 1 ? static_cast<double>(next_) / (frames_ - 1) - 0.5 : 0.0;
        p["offset_y"] = std::to_string(base_offset_ + share * sweep_mm_);
      }
      one = sim::BuildBuiltinScene(scene_, sensor_, p);
      view = &one.views[0];
    }
    sim::RenderOptions options = options_;
    options.laser.on = view->laser_on;
    frame->image = sim::Renderer(sensor_, view->scene, options).Render(seed_ + next_).image;
    frame->id = static_cast<uint64_t>(next_);
    frame->name = "sim:" + scene_ + "#" + std::to_string(next_);
    frame->arrived = std::chrono::steady_clock::now();
    ++next_;
    ++counts_.received;
    return true;
  }
  std::string description() const override { return "simulated " + scene_; }

 private:
  std::string Take(const std::string& key, const std::string& fallback) {
    const auto found = parameters_.find(key);
    if (found == parameters_.end()) return fallback;
    const std::string value = found->second;
    parameters_.erase(found);
    return value;
  }

  std::string scene_;
  std::map<std::string, std::string> parameters_;
  Sensor sensor_;
  sim::RenderOptions options_;
  sim::SimulationCase many_;
  int frames_ = 10, views_ = 0, next_ = 0;
  double sweep_mm_ = 10, base_offset_ = 0;
  uint64_t seed_ = 1;
};

}  // namespace

std::unique_ptr<FrameSource> OpenSimulation(const std::string& scene_and_settings) {
  const SourceUri uri = ParseSourceUri("sim", scene_and_settings);
  if (uri.name.empty()) throw Error("sim: give a built-in scene, e.g. sim:gapflush?gap=4&frames=20 (monosl simulate --list shows them)");
  return std::make_unique<Simulation>(uri);
}

}  // namespace monosl::acquire
