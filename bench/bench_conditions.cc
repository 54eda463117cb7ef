// The condition sweep: gap & flush joints and planes seen by randomly drawn
// sensors (1–7 lines, 20–120 mm baselines, 8–25 mm lenses, distortion, mono,
// 16-bit and colour cameras) under speckle, texture, blur, room light, stray
// light, poses inside and beyond the working range and stripes leaving the
// frame. Every frame is scored against its truth; "wrong but ok" is the
// worst outcome a gauge can have. Two image models make the frames: the
// simulator's own renderer, and the photo model (photo_model.h: the
// simulator's laser light on real photographs, with saturating stray lights
// per exposure, colour leakage, dark paint at high gain and bright rooms).
// Both have a class of glossy clear-coat joints (condition_sweep.h).
//   build/bench/bench_conditions [--model simulator|photographs|both] [--frames DIR] [--photo-frames DIR]
//                                [--photos DIR] [--cli PROGRAM] [--sensors N] [--gapflush N] [--planes N] [--identity N]
//                                [--glossy N] [--photo-sensors N] [--photo-gapflush N] [--photo-planes N]
//                                [--photo-glossy N] [--verbose]
// --cli measures the same frames with another monosl program's command line
// (an older build, say) instead of this library, so the two can be compared.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <string>

#include "condition_sweep.h"
#include "sweep_support.h"
#include "monosl/core/image_file.h"
#include "monosl/core/sensor_file.h"
#include "monosl/core/statistics.h"
#include "monosl/gapflush/gauge.h"
#include "monosl/io/gapflush_output.h"
#include "monosl/io/status_names.h"
#include "monosl/io/surface_output.h"
#include "monosl/stripe/extractor.h"
#include "monosl/surface/surface_measurement.h"

using namespace monosl;
using nlohmann::json;

namespace {

using bench::CommandOutput;
using bench::Slurp;
using bench::Value;

// The tolerance of a measurement, and "wrong": further off than three times it.
constexpr double kToleranceMm = 0.1, kToleranceDeg = 0.1;
constexpr double kWrongMm = 3 * kToleranceMm, kWrongDeg = 3 * kToleranceDeg;
constexpr double kFinePixelMm = 0.05;  // designs fine enough for micrometre gap and flush

struct Arguments {
  std::string model = "both";
  std::string frames = "build/conditions";
  std::string photo_frames = "build/conditions_photo";
  std::string photos = "/usr/share/doc/opencv-doc/examples/data";
  std::string cli;
  int sensors = 25, gapflush = 12, planes = 4, identity = 12, glossy = 2;
  int photo_sensors = 25, photo_gapflush = 10, photo_planes = 6, photo_glossy = 2;
  bool verbose = false;
};

Arguments Parse(int argc, char** argv) {
  Arguments a;
  for (int i = 1; i < argc; ++i) {
    const std::string k = argv[i];
    auto value = [&] { return bench::OptionValue(argc, argv, &i); };
    if (k == "--model") a.model = value();
    else if (k == "--frames") a.frames = value();
    else if (k == "--photo-frames") a.photo_frames = value();
    else if (k == "--photos") a.photos = value();
    else if (k == "--cli") a.cli = value();
    else if (k == "--sensors") a.sensors = std::stoi(value());
    else if (k == "--gapflush") a.gapflush = std::stoi(value());
    else if (k == "--planes") a.planes = std::stoi(value());
    else if (k == "--identity") a.identity = std::stoi(value());
    else if (k == "--glossy") a.glossy = std::stoi(value());
    else if (k == "--photo-glossy") a.photo_glossy = std::stoi(value());
    else if (k == "--photo-sensors") a.photo_sensors = std::stoi(value());
    else if (k == "--photo-gapflush") a.photo_gapflush = std::stoi(value());
    else if (k == "--photo-planes") a.photo_planes = std::stoi(value());
    else if (k == "--verbose") a.verbose = true;
    else throw std::runtime_error("unknown argument " + k);
  }
  if (a.model != "both" && a.model != "simulator" && a.model != "photographs") {
    throw std::runtime_error("--model must be simulator, photographs or both, got " + a.model);
  }
  return a;
}

// The panels' edge radius, as their user would tell the gauge (0: sharp edges).
double EdgeRadius(const json& truth) {
  return truth.contains("edge_radius_mm") ? truth["edge_radius_mm"][0].get<double>() : 0.0;
}

// The frame measured by this library, as the command line would print it.
json MeasureHere(const std::string& folder, const std::string& kind, const json& truth) {
  const Sensor sensor = LoadSensor(folder + "/sensor.yaml");
  const cv::Mat image = ReadImage(folder + "/image.png");
  const cv::Mat background = std::filesystem::exists(folder + "/image_off.png") ? ReadImage(folder + "/image_off.png") : cv::Mat();
  if (kind == "gapflush") {
    gapflush::GapFlushOptions options;
    if (EdgeRadius(truth) > 0.0) {
      options.edge = gapflush::EdgeModel::kRadius;
      options.edge_radius_mm = EdgeRadius(truth);
    }
    const gapflush::GapFlushGauge gauge(sensor, options);
    return io::GapFlushToJson(gauge.Measure(image, background));
  }
  const surface::SurfaceMeasurement m =
      surface::MeasureSurface(sensor, {image}, background.empty() ? std::vector<cv::Mat>{} : std::vector<cv::Mat>{background}, {}, {});
  return io::SurfaceToJson(m, {"image.png"});
}

// The frame measured by another monosl program's command line.
json MeasureWithCli(const std::string& program, const std::string& folder, const std::string& kind, const json& truth) {
  std::string command = program + (kind == "gapflush" ? " gapflush" : " surface") + " --json --sensor '" + folder + "/sensor.yaml'";
  if (kind == "gapflush" && EdgeRadius(truth) > 0.0) command += " --edge radius=" + std::to_string(EdgeRadius(truth));
  if (std::filesystem::exists(folder + "/image_off.png")) command += " --background '" + folder + "/image_off.png'";
  command += " '" + folder + "/image.png'";
  const json out = json::parse(CommandOutput(command), nullptr, false);
  if (out.is_discarded() || !out.is_object()) return {{"status", "error"}, {"reason", "the program printed no JSON"}};
  return out;
}


struct Tally {
  int frames = 0;
  std::map<std::string, int> expected;        // frames per expected outcome
  int measure_right = 0, measure_total = 0;   // unique, in range: ok and right
  int range_right = 0, range_total = 0;       // unique, beyond range: out_of_range
  int undecided_ambiguous = 0, undecided_decided = 0, undecided_total = 0;
  int no_answer_right = 0, no_answer_total = 0;
  int wrong_but_ok = 0, ok_when_out_of_range = 0;
  int ok_beyond_tolerance = 0;  // ok, right within three tolerances but not within one
  std::map<std::string, int> not_measured;  // status of unique in-range frames not measured
  std::vector<double> error_a, error_b;     // gap & flush (µm) or angle (°) & distance (mm) of measured frames
  std::vector<double> pixel_mm;             // … and what a pixel spans at their depth
  std::vector<double> times;
  std::vector<std::string> notes;           // one line per frame that went wrong
};

// Per condition class: the frames with a unique answer measured right, wrong but ok, and the time.
struct ClassTally {
  int frames = 0, unique = 0, measured = 0, wrong_but_ok = 0;
  std::vector<double> times;
};

bool Right(const json& truth, const json& result, double* a, double* b) {
  if (truth["kind"] == "gapflush") {
    *a = std::abs(Value(result, "gap_mm") - truth["gap_mm"].get<double>());
    *b = std::abs(Value(result, "flush_mm") - truth["flush_mm"].get<double>());
    return *a <= kWrongMm && *b <= kWrongMm;
  }
  *a = std::abs(Value(result, "angle_deg") - truth["angle_deg"].get<double>());
  *b = std::abs(Value(result, "distance_mm") - truth["distance_mm"].get<double>());
  return *a <= kWrongDeg && *b <= kWrongMm;
}

// `pixel_mm`: what one pixel spans at the frame's depth, facing the camera.
void Score(const json& truth, const json& result, const std::string& name, double pixel_mm, Tally* t, ClassTally* c) {
  ++t->frames;
  const std::string expected = truth["expected"];
  ++t->expected[expected];
  const std::string status = result.value("status", "error");
  t->times.push_back(Value(result, "milliseconds"));
  double a = NAN, b = NAN;
  const bool ok = status == "ok";
  const bool right = ok && Right(truth, result, &a, &b);
  const bool gapflush = truth["kind"] == "gapflush";
  auto note = [&](const std::string& what) {
    char text[600];
    std::snprintf(text, sizeof text, "  %s [%s] expected %s, got %s%s%s — %s | %s", name.c_str(), truth["sensor_summary"].get<std::string>().c_str(),
                  expected.c_str(), status.c_str(), what.empty() ? "" : ": ", what.c_str(), result.value("reason", "").c_str(),
                  truth["conditions"].get<std::string>().c_str());
    t->notes.push_back(text);
  };
  char values[120];
  std::snprintf(values, sizeof values, gapflush ? "errors %.3f / %.3f mm" : "errors %.3f° / %.3f mm", a, b);
  ++c->frames;
  c->times.push_back(Value(result, "milliseconds"));
  if (ok && !right) {
    ++t->wrong_but_ok;
    ++c->wrong_but_ok;
    note(std::string("WRONG BUT OK, ") + values);
  }
  if (expected == "measure") {
    ++c->unique;
    c->measured += right;
  }
  if (right && (gapflush ? std::max(a, b) > kToleranceMm : (a > kToleranceDeg || b > kToleranceMm))) ++t->ok_beyond_tolerance;
  if (expected == "measure") {
    ++t->measure_total;
    if (right) {
      ++t->measure_right;
      t->error_a.push_back(gapflush ? 1000.0 * a : a);
      t->error_b.push_back(gapflush ? 1000.0 * b : b);
      t->pixel_mm.push_back(pixel_mm);
    } else if (!ok) {
      ++t->not_measured[status];
      note("");
    }
  } else if (expected == "out_of_range") {
    ++t->range_total;
    if (status == "out_of_range") {
      ++t->range_right;
    } else {
      if (ok) ++t->ok_when_out_of_range;
      note(ok ? std::string("ok beyond the range, ") + values : "");
    }
  } else if (expected == "undecided") {
    ++t->undecided_total;
    if (status == "ambiguous") {
      ++t->undecided_ambiguous;
    } else if (right || status == "out_of_range") {
      ++t->undecided_decided;
    } else if (!ok) {
      note("");
    }
  } else {
    ++t->no_answer_total;
    if (!ok) ++t->no_answer_right;
  }
}

double Share(int part, int whole) { return whole ? 100.0 * part / whole : 100.0; }

void Report(const char* title, const Tally& t, bool gapflush, bool verbose) {
  std::printf("\n== %s: %d frames (", title, t.frames);
  bool first = true;
  for (const auto& [k, n] : t.expected) {
    std::printf("%s%d %s", first ? "" : ", ", n, k.c_str());
    first = false;
  }
  std::printf(")\n");
  std::printf("  measured right, where a unique answer exists   %4d / %-4d  %5.1f %%   target ≥ 98 %%\n", t.measure_right,
              t.measure_total, Share(t.measure_right, t.measure_total));
  std::printf("  wrong but ok (error > %.1f %s)                 %4d          target 0\n", gapflush ? kWrongMm : kWrongDeg,
              gapflush ? "mm" : "° or mm", t.wrong_but_ok);
  std::printf("  ok with an error over one tolerance (%.1f %s)    %4d\n", gapflush ? kToleranceMm : kToleranceDeg, gapflush ? "mm" : "° or mm",
              t.ok_beyond_tolerance);
  std::printf("  beyond the range: out_of_range                  %4d / %-4d  %5.1f %%   (ok there: %d)\n", t.range_right, t.range_total,
              Share(t.range_right, t.range_total), t.ok_when_out_of_range);
  std::printf("  fewer lines than the sensor has: ambiguous      %4d / %-4d, decided right by geometry %d\n", t.undecided_ambiguous,
              t.undecided_total, t.undecided_decided);
  std::printf("  right non-ok status where no unique answer      %4d / %-4d  %5.1f %%   target 100 %%\n",
              t.undecided_ambiguous + t.undecided_decided + t.range_right + t.no_answer_right,
              t.undecided_total + t.range_total + t.no_answer_total,
              Share(t.undecided_ambiguous + t.undecided_decided + t.range_right + t.no_answer_right,
                    t.undecided_total + t.range_total + t.no_answer_total));
  std::printf("  too few stripes for any answer: not ok          %4d / %-4d\n", t.no_answer_right, t.no_answer_total);
  if (!t.not_measured.empty()) {
    std::printf("  not measured, by status:");
    for (const auto& [status, n] : t.not_measured) std::printf(" %s %d", status.c_str(), n);
    std::printf("\n");
  }
  auto max = [](const std::vector<double>& v) { return v.empty() ? NAN : *std::max_element(v.begin(), v.end()); };
  if (gapflush) {
    std::printf("  errors of the measured frames: gap mean %.1f max %.1f µm, flush mean %.1f max %.1f µm   targets 10 / 25 µm\n",
                Mean(t.error_a), max(t.error_a), Mean(t.error_b), max(t.error_b));
    // The same in pixels, and on the designs fine enough for micrometres (the thesis's pixel spans 0.03 mm).
    std::vector<double> gap_px, flush_px, fine_gap, fine_flush;
    for (size_t i = 0; i < t.error_a.size(); ++i) {
      if (!std::isfinite(t.pixel_mm[i])) continue;  // a frame whose truth has no depth at the joint
      gap_px.push_back(t.error_a[i] / 1000.0 / t.pixel_mm[i]);
      flush_px.push_back(t.error_b[i] / 1000.0 / t.pixel_mm[i]);
      if (t.pixel_mm[i] <= kFinePixelMm) {
        fine_gap.push_back(t.error_a[i]);
        fine_flush.push_back(t.error_b[i]);
      }
    }
    std::printf("  … in pixels at the joint's depth: gap mean %.3f max %.3f px, flush mean %.3f max %.3f px\n", Mean(gap_px), max(gap_px),
                Mean(flush_px), max(flush_px));
    std::printf("  … frames where a pixel spans ≤ %.2f mm (%zu): gap mean %.1f max %.1f µm, flush mean %.1f max %.1f µm\n", kFinePixelMm,
                fine_gap.size(), Mean(fine_gap), max(fine_gap), Mean(fine_flush), max(fine_flush));
  } else {
    std::printf("  errors of the measured frames: angle mean %.4f° max %.4f°, distance mean %.4f max %.4f mm   target angle mean 0.02°\n",
                Mean(t.error_a), max(t.error_a), Mean(t.error_b), max(t.error_b));
  }
  std::vector<double> times = t.times;
  std::sort(times.begin(), times.end());
  std::printf("  time per frame: median %.1f ms, 95th percentile %.1f ms\n", Median(times),
              times.empty() ? NAN : times[static_cast<size_t>(0.95 * (times.size() - 1))]);
  if (verbose || !t.notes.empty()) {
    const size_t shown = verbose ? t.notes.size() : std::min<size_t>(t.notes.size(), 40);
    for (size_t i = 0; i < shown; ++i) std::printf("%s\n", t.notes[i].c_str());
    if (shown < t.notes.size()) std::printf("  … %zu more (--verbose)\n", t.notes.size() - shown);
  }
}

void ReportClasses(const std::map<std::string, ClassTally>& classes) {
  std::printf("\n== per condition class (gap & flush and planes)\n");
  std::printf("  %-26s %7s | %-22s | %12s | %s\n", "class", "frames", "measured right (unique)", "wrong but ok", "time median / 95 % ms");
  for (const auto& [name, c] : classes) {
    std::vector<double> times = c.times;
    std::sort(times.begin(), times.end());
    std::printf("  %-26s %7d | %4d / %-4d %6.1f %%    | %12d | %.1f / %.1f\n", name.c_str(), c.frames, c.measured, c.unique,
                Share(c.measured, c.unique), c.wrong_but_ok, Median(times), times.empty() ? NAN : times[static_cast<size_t>(0.95 * (times.size() - 1))]);
  }
}

// How well geometry tells a plane's true line assignment from the shifted
// ones when an outer line has left the frame: per frame, the decision and the
// bends of the true and the least bent other assignment.
struct IdentityStudy {
  int frames = 0, unique = 0, decided_right = 0, decided_wrong = 0, ambiguous = 0, other = 0;
  std::map<std::string, int> basis;  // how the right decisions were made
  std::vector<double> ratios;  // rival bend / true bend
  std::vector<std::string> notes;
};

void StudyIdentity(const std::string& folder, const json& truth, IdentityStudy* study) {
  const Sensor sensor = LoadSensor(folder + "/sensor.yaml");
  const cv::Mat image = ReadImage(folder + "/image.png");
  const cv::Mat background = std::filesystem::exists(folder + "/image_off.png") ? ReadImage(folder + "/image_off.png") : cv::Mat();
  const stripe::StripeResult r = stripe::StripeExtractor({}, &sensor).Extract(image, background);
  const std::vector<int> visible = truth["visible_planes"].get<std::vector<int>>();
  ++study->frames;
  if (static_cast<int>(visible.size()) == sensor.plane_count() || visible.size() < 3) {
    ++study->unique;  // every line in view, or too few for geometry: not part of the study
    return;
  }
  const stripe::IdentityGroup* group = nullptr;
  for (const stripe::IdentityGroup& g : r.groups)
    if (!group || g.points > group->points) group = &g;
  if (!group) {
    ++study->other;
    return;
  }
  // The true assignment: the chains' planes as the truth's visible planes in order.
  auto is_true = [&](const stripe::IdentityAlternative& a) {
    std::vector<int> planes = a.planes;
    std::sort(planes.begin(), planes.end());
    planes.erase(std::unique(planes.begin(), planes.end()), planes.end());
    return planes == visible;
  };
  double true_bend = NAN, rival_bend = NAN;
  for (const auto& a : group->alternatives) {
    if (is_true(a)) true_bend = a.bend_px;
    else if (!(a.bend_px >= rival_bend)) rival_bend = a.bend_px;
  }
  if (group->basis == stripe::IdentityBasis::kUndecided) {
    ++study->ambiguous;
  } else if (is_true(group->alternatives.front())) {
    ++study->decided_right;
    ++study->basis[io::ToString(group->basis)];
  } else {
    ++study->decided_wrong;
    study->notes.push_back("  " + folder + ": decided " + group->description + " by " + io::ToString(group->basis));
  }
  if (std::isfinite(true_bend) && std::isfinite(rival_bend) && true_bend > 0) study->ratios.push_back(rival_bend / true_bend);
}

void ReportIdentity(const IdentityStudy& t) {
  std::printf("\n== identity study: %d plane frames beyond the working range (%d with every line in view or under three, left out)\n",
              t.frames, t.unique);
  const int n = t.frames - t.unique;
  std::printf("  decided right %d (", t.decided_right);
  for (const auto& [basis, count] : t.basis) std::printf(" by %s %d", basis.c_str(), count);
  std::printf(" ), ambiguous %d, decided wrong %d, other %d (of %d)\n", t.ambiguous, t.decided_wrong, t.other, n);
  std::vector<double> r = t.ratios;
  std::sort(r.begin(), r.end());
  if (!r.empty()) {
    auto q = [&](double f) { return r[static_cast<size_t>(f * (r.size() - 1))]; };
    std::printf("  bend of the least bent wrong assignment over the true one: min %.2f, 10%% %.2f, median %.2f, 90%% %.2f\n", r.front(),
                q(0.1), q(0.5), q(0.9));
  }
  for (const auto& line : t.notes) std::printf("%s\n", line.c_str());
}

// Renders (or finds in the cache) and measures one image model's frames, and reports them.
void RunModel(const Arguments& a, bench::ImageModel model, const std::vector<bench::DrawnSensor>& sensors,
              const std::vector<bench::DrawnFrame>& frames, const std::string& root) {
  std::printf("\n######## image model: %s — %zu sensors, %zu frames in %s, measured by %s\n", bench::ToString(model), sensors.size(),
              frames.size(), root.c_str(), a.cli.empty() ? "this library" : a.cli.c_str());
  for (const auto& s : sensors) std::printf("  sensor %2d: %s\n", s.index, s.summary.c_str());
  Tally gapflush, planes;
  std::map<std::string, ClassTally> classes;
  for (size_t k = 0; k < frames.size(); ++k) {
    char name[32];
    std::snprintf(name, sizeof name, "%04zu", k);
    const std::string folder = root + "/" + name;
    bench::RenderFrame(sensors[frames[k].sensor], frames[k], folder);
    const json truth = json::parse(Slurp(folder + "/truth.json"));
    json result;
    try {
      result = a.cli.empty() ? MeasureHere(folder, frames[k].kind, truth) : MeasureWithCli(a.cli, folder, frames[k].kind, truth);
    } catch (const std::exception& e) {
      result = {{"status", "error"}, {"reason", e.what()}};
    }
    const double pixel_mm = bench::Value(truth, "depth_mm") / sensors[frames[k].sensor].sensor.camera().fx();
    Score(truth, result, std::string(name) + " " + frames[k].kind, pixel_mm, frames[k].kind == "gapflush" ? &gapflush : &planes,
          &classes[frames[k].condition_class]);
    if ((k + 1) % 50 == 0) std::fprintf(stderr, "  %s: %zu of %zu frames\n", bench::ToString(model), k + 1, frames.size());
  }
  Report("gap & flush", gapflush, true, a.verbose);
  Report("planes", planes, false, a.verbose);
  ReportClasses(classes);
  if (model == bench::ImageModel::kSimulator && a.identity > 0 && a.cli.empty()) {
    IdentityStudy study;
    const auto identity_frames = bench::DrawIdentityFrames(sensors, a.identity, 2026);
    for (size_t k = 0; k < identity_frames.size(); ++k) {
      const std::string folder = root + "/identity_" + std::to_string(k);
      bench::RenderFrame(sensors[identity_frames[k].sensor], identity_frames[k], folder);
      StudyIdentity(folder, json::parse(Slurp(folder + "/truth.json")), &study);
    }
    ReportIdentity(study);
  }
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const Arguments a = Parse(argc, argv);
    if (a.model != "photographs") {
      const auto sensors = bench::DrawSensors(a.sensors, 2026);
      // The glossy frames come after the others, so the others' cached folders keep their numbers.
      std::vector<bench::DrawnFrame> frames = bench::DrawFrames(sensors, a.gapflush, a.planes, 2026);
      for (const bench::DrawnFrame& f : bench::DrawGlossyFrames(sensors, a.glossy, 2026)) frames.push_back(f);
      RunModel(a, bench::ImageModel::kSimulator, sensors, frames, a.frames);
    }
    if (a.model != "simulator") {
      // Sensors of their own: the photo model is not tried on the designs the simulator's frames were.
      const auto sensors = bench::DrawSensors(a.photo_sensors, 3031);
      const auto photographs = bench::Photographs(a.photos);
      RunModel(a, bench::ImageModel::kPhotographs, sensors,
               bench::DrawPhotoFrames(sensors, a.photo_gapflush, a.photo_planes, a.photo_glossy, 3031, photographs), a.photo_frames);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_conditions: %s\n", e.what());
    return 2;
  }
  return 0;
}
