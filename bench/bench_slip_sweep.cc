// The slip sweep: grasped objects under the conditions gripper cameras see.
// Face tilts up to 30° about both axes, labels of contrast 0.1–0.5, grainy
// faces, textured backgrounds beside narrow faces, label edges near the
// image border, the hidden edge at any side (left and right with a laser
// line down the image), room light, mono and colour cameras. Each sequence
// slips and turns at programmed frames; every frame is scored against the
// truth.
//   build/bench/bench_slip_sweep [--frames DIR] [--cli PROGRAM] [--sequences N] [--verbose]
//     [--only K --set key=value … --frames OTHER_DIR]   (one sequence with scene parameters changed, for studies)
// --cli measures the same frames with another monosl program's command line.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "monosl/core/error.h"
#include "monosl/core/image_file.h"
#include "monosl/core/sensor_design.h"
#include "monosl/core/sensor_file.h"
#include "monosl/io/status_names.h"
#include "monosl/sim/builtin_scenes.h"
#include "monosl/sim/renderer.h"
#include "monosl/slip/face_pose.h"
#include "monosl/slip/features.h"
#include "monosl/slip/slip_tracker.h"
#include "sweep_support.h"

using namespace monosl;
using nlohmann::json;

namespace {

constexpr int kFormatVersion = 4;  // bump when the drawing changes, so cached frames are rendered again
constexpr int kFrames = 12;
constexpr const char* kEventFrames = "3,6,9";
constexpr const char* kSlips = "0.3,0.8,0.6";
constexpr const char* kRotations = "1,0,0.5";
constexpr double kThreshold = 0.5;
constexpr double kSlipTolerance = 0.1;  // the largest slip error the target allows (mm)

struct Arguments {
  std::string frames = "build/slip_sweep";
  std::string cli;
  int sequences = 40, only = -1;
  std::map<std::string, std::string> set;  // scene parameters overridden (for studies: use another --frames folder)
  bool verbose = false;
};

Arguments Parse(int argc, char** argv) {
  Arguments a;
  for (int i = 1; i < argc; ++i) {
    const std::string k = argv[i];
    auto value = [&] { return bench::OptionValue(argc, argv, &i); };
    if (k == "--frames") a.frames = value();
    else if (k == "--cli") a.cli = value();
    else if (k == "--sequences") a.sequences = std::stoi(value());
    else if (k == "--verbose") a.verbose = true;
    else if (k == "--only") a.only = std::stoi(value());
    else if (k == "--set") {
      const std::string kv = value();
      const size_t eq = kv.find('=');
      if (eq == std::string::npos) throw Error("--set needs key=value");
      a.set[kv.substr(0, eq)] = kv.substr(eq + 1);
    }
    else throw Error("unknown argument " + k);
  }
  return a;
}

Sensor SlipSensor(bool down) {
  SensorDesign design = BuiltinDesign("slip");
  if (down) design.direction = StripeDirection::kDown;
  return DesignSensor(design);
}

struct DrawnSequence {
  bool down = false;  // the laser line runs down the image
  std::map<std::string, std::string> scene;
  sim::RenderOptions render;
  std::string conditions;
};

// One sequence's scene and camera; redrawn until the scene can be built.
DrawnSequence DrawSequence(int index) {
  bench::Draw d(2026, 100 + index);
  for (int attempt = 0;; ++attempt) {
    DrawnSequence s;
    s.down = d.Chance(0.3);
    const Sensor sensor = SlipSensor(s.down);
    const double distance = d.Uniform(350, 950);
    const double field = (s.down ? 960 : 1280) * 3.75e-3 * distance / 8.0;  // along the visible edge (mm)
    const double albedo = d.Uniform(0.3, 0.9), contrast = d.Uniform(0.1, 0.5);
    auto& p = s.scene;
    p["distance"] = bench::Number(distance);
    p["hidden"] = s.down ? (d.Chance(0.5) ? "left" : "right") : (d.Chance(0.5) ? "top" : "bottom");
    p["tilt_x"] = bench::Number(d.Uniform(-30, 30));
    p["tilt_y"] = bench::Number(d.Uniform(-30, 30));
    p["spin"] = bench::Number(d.Uniform(-8, 8));
    p["label_width"] = bench::Number(d.Uniform(0.25, 0.8) * field * std::pow(0.85, attempt));
    p["visible"] = bench::Number(d.Uniform(0.15, 0.95));
    p["albedo"] = bench::Number(albedo);
    p["label_albedo"] = bench::Number(albedo * (1.0 - contrast));
    p["texture"] = bench::Number(d.Chance(0.5) ? d.Uniform(0.03, 0.15) : 0.0);
    const bool narrow = d.Chance(0.4);
    if (narrow) {
      p["face_width"] = bench::Number(std::stod(p["label_width"]) + d.Uniform(20, 200));
      p["background_albedo"] = bench::Number(d.Uniform(0.04, 0.5));
      p["background_texture"] = bench::Number(d.Uniform(0.0, 0.3));
    }
    p["ambient"] = bench::Number(d.Uniform(0.1, 0.5));
    p["frames"] = std::to_string(kFrames);
    p["event_frames"] = kEventFrames;
    p["slips"] = kSlips;
    p["rotations"] = kRotations;
    p["threshold"] = bench::Number(kThreshold);
    sim::RenderOptions& o = s.render;
    o.camera.supersampling = 2;
    o.camera.jitter = true;
    o.camera.speckle_contrast = d.Uniform(0.1, 0.3);
    o.camera.blur_sigma_px = d.Uniform(0.5, 1.2);
    o.camera.colour = d.Chance(0.3);
    if (o.camera.colour) o.laser.colour = {1.0, 0.08, 0.04};
    // An exposure a user would set: the face at 0.3…0.7 of full scale, the laser line
    // 0.3…0.8 above it.
    const double ambient = std::stod(p["ambient"]);
    o.camera.exposure = d.Uniform(0.3, 0.7) / (ambient * albedo);
    o.laser.power = d.Uniform(0.3, 0.8) / (albedo * o.camera.exposure);
    // A line 0.6…1.5 px thick (σ) where it meets the face, as a focused laser at this range.
    o.laser.sheet_sigma_mm = d.Uniform(0.6, 1.5) * distance / sensor.camera().fx();
    o.laser.divergence_mrad = 0.0;
    try {
      sim::BuildBuiltinScene("slip_sequence", sensor, p);
    } catch (const Error&) {
      if (attempt < 20) continue;
      throw;
    }
    char text[240];
    std::snprintf(text, sizeof text, "%s, %s hidden, %.0f mm, tilt %s°/%s°, contrast %.2f%s%s%s", s.down ? "line down" : "line across",
                  p["hidden"].c_str(), distance, p["tilt_x"].c_str(), p["tilt_y"].c_str(), contrast,
                  std::stod(p["texture"]) > 0 ? ", grainy" : "", narrow ? ", narrow face" : "", o.camera.colour ? ", colour" : "");
    s.conditions = text;
    return s;
  }
}

std::string FrameName(int k) {
  char name[32];
  std::snprintf(name, sizeof name, "frame_%04d.png", k);
  return name;
}

void RenderSequence(const DrawnSequence& s, int index, const std::string& folder) {
  if (bench::IsCached(folder, kFormatVersion, index)) return;
  bench::FreshFolder(folder);
  const Sensor sensor = SlipSensor(s.down);
  const sim::SimulationCase simulation = sim::BuildBuiltinScene("slip_sequence", sensor, s.scene);
  for (size_t k = 0; k < simulation.views.size(); ++k) {
    const sim::Renderer renderer(sensor, simulation.views[k].scene, s.render);
    WriteImage(folder + "/" + FrameName(static_cast<int>(k)), renderer.Render(1000 * index + k).image);
  }
  SaveSensor(sensor, folder + "/sensor.yaml");
  json truth = simulation.truth;
  truth["views"] = json::array();
  for (const sim::SimView& view : simulation.views) truth["views"].push_back(view.truth);
  truth["scene_parameters"] = s.scene;
  truth["format_version"] = kFormatVersion;
  truth["frame_seed"] = index;
  truth["conditions"] = s.conditions;
  std::FILE* out = std::fopen((folder + "/truth.json").c_str(), "w");
  std::fputs(truth.dump(1).c_str(), out);
  std::fclose(out);
}

// Per frame, what the slip command would print.
std::vector<json> MeasureHere(const std::string& folder) {
  const Sensor sensor = LoadSensor(folder + "/sensor.yaml");
  slip::SlipTracker tracker(kThreshold);
  std::vector<json> out;
  for (int k = 0; k < kFrames; ++k) {
    const slip::SlipReading r =
        tracker.Update(slip::EstimateFacePose(slip::DetectSlipFeatures(ReadImage(folder + "/" + FrameName(k)), sensor), sensor));
    json j = {{"status", io::ToString(r.status)}, {"reason", r.reason}};
    if (r.measured) j.update({{"slip_mm", r.slip_mm}, {"rotation_deg", r.rotation_deg}, {"event", r.event}});
    out.push_back(j);
  }
  return out;
}

std::vector<json> MeasureWithCli(const std::string& program, const std::string& folder) {
  std::string command = program + " slip --json --threshold " + bench::Number(kThreshold) + " --sensor '" + folder + "/sensor.yaml'";
  for (int k = 0; k < kFrames; ++k) command += " '" + folder + "/" + FrameName(k) + "'";
  std::vector<json> out;
  const std::string text = bench::CommandOutput(command);
  size_t start = 0;
  while (start < text.size()) {
    const size_t end = text.find('\n', start);
    const json line = json::parse(text.substr(start, end - start), nullptr, false);
    if (line.is_object()) out.push_back(line);
    if (end == std::string::npos) break;
    start = end + 1;
  }
  out.resize(kFrames, json{{"status", "error"}, {"reason", "the program printed no line for this frame"}});
  return out;
}

struct Tally {
  int frames = 0, ok = 0, missed_events = 0, false_events = 0, events = 0;
  double sum_sq = 0, max_slip = 0, max_rotation = 0;
  std::map<std::string, int> statuses;
  std::vector<std::string> notes;
};

Eigen::Vector3d ReferencePoint(const json& view) {
  const json& r = view["reference_mm"];
  return Eigen::Vector3d(r[0].get<double>(), r[1].get<double>(), r[2].get<double>());
}

// The tracker measures from the first frame it could measure, and each increment from the last one it measured:
// the truth is taken the same way, so a frame it could not measure does not count against the ones after it.
void Score(const json& truth, const std::vector<json>& readings, const std::string& name, Tally* t) {
  int first = -1, last = -1;
  for (int k = 0; k < kFrames; ++k) {
    const json& got = readings[k];
    ++t->frames;
    const std::string status = got.value("status", "error");
    const bool measured = status == "ok";
    const Eigen::Vector3d here = ReferencePoint(truth["views"][k]);
    const bool event = last >= 0 && (here - ReferencePoint(truth["views"][last])).norm() > kThreshold;
    if (!measured) {
      ++t->statuses[status];
      t->notes.push_back("  " + name + " frame " + std::to_string(k) + ": " + status + " — " + got.value("reason", "") + " | " +
                         truth["conditions"].get<std::string>());
      continue;
    }
    if (first < 0) first = k;
    t->events += event;
    ++t->ok;
    const double want_slip = (here - ReferencePoint(truth["views"][first])).norm();
    const double want_rotation =
        truth["views"][k]["rotation_deg"].get<double>() - truth["views"][first]["rotation_deg"].get<double>();
    const double e = bench::Value(got, "slip_mm") - want_slip;
    if (std::abs(e) > kSlipTolerance) {
      char text[120];
      std::snprintf(text, sizeof text, ": ok, but the slip is %+.3f mm off", e);
      t->notes.push_back("  " + name + " frame " + std::to_string(k) + text + " | " + truth["conditions"].get<std::string>());
    }
    t->sum_sq += e * e;
    t->max_slip = std::max(t->max_slip, std::abs(e));
    t->max_rotation = std::max(t->max_rotation, std::abs(bench::Value(got, "rotation_deg") - want_rotation));
    const bool said = got.value("event", false);
    t->missed_events += event && !said;
    t->false_events += !event && said;
    last = k;
  }
}

void Report(const Tally& t, bool verbose) {
  std::printf("\n== %d frames\n", t.frames);
  std::printf("  frames ok                    %4d / %-4d  %5.1f %%   target ≥ 99 %%\n", t.ok, t.frames, 100.0 * t.ok / t.frames);
  if (!t.statuses.empty()) {
    std::printf("  not ok, by status:");
    for (const auto& [status, n] : t.statuses) std::printf(" %s %d", status.c_str(), n);
    std::printf("\n");
  }
  std::printf("  slip error of ok frames      RMS %.4f mm, max %.4f mm   targets 0.05 / 0.1 mm\n",
              t.ok ? std::sqrt(t.sum_sq / t.ok) : NAN, t.max_slip);
  std::printf("  rotation error               max %.3f°   target 0.2°\n", t.max_rotation);
  std::printf("  events: %d in the truth, %d missed, %d false   target 0 / 0\n", t.events, t.missed_events, t.false_events);
  const size_t shown = verbose ? t.notes.size() : std::min<size_t>(t.notes.size(), 30);
  for (size_t i = 0; i < shown; ++i) std::printf("%s\n", t.notes[i].c_str());
  if (shown < t.notes.size()) std::printf("  … %zu more (--verbose)\n", t.notes.size() - shown);
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const Arguments a = Parse(argc, argv);
    std::printf("slip sweep: %d sequences of %d frames in %s (events at frames %s: slips %s mm, turns %s°), measured by %s\n",
                a.sequences, kFrames, a.frames.c_str(), kEventFrames, kSlips, kRotations, a.cli.empty() ? "this library" : a.cli.c_str());
    Tally tally;
    for (int i = 0; i < a.sequences; ++i) {
      if (a.only >= 0 && i != a.only) continue;
      DrawnSequence s = DrawSequence(i);
      for (const auto& [key, value] : a.set) s.scene[key] = value;
      char name[16];
      std::snprintf(name, sizeof name, "%03d", i);
      const std::string folder = a.frames + "/" + name;
      RenderSequence(s, i, folder);
      const json truth = json::parse(bench::Slurp(folder + "/truth.json"));
      const std::vector<json> readings = a.cli.empty() ? MeasureHere(folder) : MeasureWithCli(a.cli, folder);
      std::printf("  %s: %s\n", name, s.conditions.c_str());
      std::fflush(stdout);
      Score(truth, readings, name, &tally);
    }
    Report(tally, a.verbose);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_slip_sweep: %s\n", e.what());
    return 2;
  }
  return 0;
}
