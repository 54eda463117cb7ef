// monosl gapflush — gap & flush of car body panels.
#include <cmath>
#include <cstdio>
#include <iostream>
#include <any>
#include <memory>

#include "cli_util.h"
#include "monosl/core/file_checks.h"
#include "frame_stream.h"
#include "monosl/acquire/range_trigger.h"
#include "monosl/core/image_file.h"
#include "monosl/gapflush/gauge.h"
#include "monosl/io/gapflush_output.h"
#include "monosl/io/overlay.h"

namespace monosl::cli {
namespace {

struct GapFlushCliOptions {
  std::vector<std::string> images;
  std::vector<std::string> backgrounds;
  std::string sensor = "thesis";
  std::string reference = "left";
  std::string edge = "sharp";
  std::string overlay;
  std::string truth;
  std::optional<double> window;
  std::optional<double> nominal_gap, tol_gap, nominal_flush, tol_flush;
  bool no_range_check = false;
  bool json = false;
  bool each = false;
  StreamOptions stream;  // --threads, --source, --max-frames, --duration
  std::string trigger = "each";
  std::optional<int> combine;  // with --trigger range; 5 when not given
};

// --trigger range: frames with the target in range are gathered, K at a time
// (or fewer when the target leaves), and each group printed as one combined
// result; frames without it are not printed.
Grouping RangeTrigger(const gapflush::GapFlushGauge& gauge, int k) {
  struct Frame {
    gapflush::GapFlushResult result;
    std::string source;
  };
  auto trigger = std::make_shared<acquire::RangeTrigger<Frame>>(k, true);
  return [&gauge, trigger](StreamResult&& r, bool end) {
    std::vector<StreamResult> out;
    std::optional<std::vector<Frame>> group;
    if (end) {
      group = trigger->Finish();
    } else {
      const auto* result = std::any_cast<gapflush::GapFlushResult>(&r.measurement);
      const bool in_range = result && gapflush::TargetInRange(*result);
      group = trigger->Add({in_range ? *result : gapflush::GapFlushResult{}, r.source}, in_range);
    }
    if (!group) return out;
    std::vector<gapflush::GapFlushResult> results;
    std::vector<std::string> sources;
    for (Frame& f : *group) {
      results.push_back(std::move(f.result));
      sources.push_back(std::move(f.source));
    }
    const gapflush::GapFlushResult combined = gauge.Combine(results);
    StreamResult c{io::GapFlushToJson(combined), io::GapFlushSummary(combined), {}, sources.front()};
    if (sources.size() > 1) c.source += " … " + sources.back();
    c.json["frames"] = sources;
    out.push_back(std::move(c));
    return out;
  };
}

gapflush::GapFlushOptions ToOptions(const GapFlushCliOptions& o) {
  gapflush::GapFlushOptions g;
  g.reference = gapflush::ReferenceSideFromString(o.reference);
  if (o.edge == "sharp") {
    g.edge = gapflush::EdgeModel::kSharp;
  } else if (o.edge.rfind("radius=", 0) == 0) {
    g.edge = gapflush::EdgeModel::kRadius;
    g.edge_radius_mm = ParseNumberList(o.edge.substr(7), "--edge radius", 1)[0];
  } else {
    throw Error("--edge must be sharp or radius=R (R in mm, e.g. radius=2), got '" + o.edge + "'");
  }
  if (o.window) g.surface_window_mm = *o.window;
  if (o.nominal_gap.has_value() != o.tol_gap.has_value()) throw Error("give --nominal-gap and --tol-gap together");
  if (o.nominal_flush.has_value() != o.tol_flush.has_value()) throw Error("give --nominal-flush and --tol-flush together");
  if (o.nominal_gap) g.gap_tolerance = gapflush::Tolerance{*o.nominal_gap, *o.tol_gap};
  if (o.nominal_flush) g.flush_tolerance = gapflush::Tolerance{*o.nominal_flush, *o.tol_flush};
  g.check_working_range = !o.no_range_check;
  return g;
}

// "measured 10.161 (true 10.164, error −3 µm)" lines against a simulator truth file.
void PrintAgainstTruth(const gapflush::GapFlushResult& r, const std::string& path) {
  const nlohmann::json truth = ReadTruthFile(path);
  if (!truth.contains("gap_mm") || !truth.contains("flush_mm")) throw Error(path + ": has no gap_mm and flush_mm to compare with");
  const double gap = TruthNumber(truth, "gap_mm", path), flush = TruthNumber(truth, "flush_mm", path);
  std::printf("  truth  gap %.3f mm  flush %+.3f mm\n", gap, flush);
  if (std::isfinite(r.gap_mm)) {
    std::printf("  error  gap %+.1f µm  flush %+.1f µm\n", 1000.0 * (r.gap_mm - gap), 1000.0 * (r.flush_mm - flush));
  }
}

// Every image, video frame or camera frame measured on its own, on several threads.
void RunStream(const GapFlushCliOptions& o, const Sensor& sensor, const gapflush::GapFlushOptions& options) {
  if (!o.overlay.empty() || !o.truth.empty()) {
    throw Error("--overlay and --truth are for one joint's measurement; leave them out when measuring every frame");
  }
  StreamOptions stream = o.stream;
  stream.inputs = o.images;
  stream.backgrounds = o.backgrounds;
  stream.json = o.json;
  gapflush::GaugesByBayer gauges(sensor, options);
  if (o.trigger != "each" && o.trigger != "range") throw Error("--trigger must be each or range, got '" + o.trigger + "'");
  if (o.combine && o.trigger != "range") {
    throw Error("--combine goes with --trigger range (K frames with the joint in range combined into each result); without it every "
                "frame is measured on its own");
  }
  const gapflush::GapFlushGauge& combining = gauges.For(BayerPattern::kNone);
  MeasureStream(
      stream,
      [&](const StreamFrame& frame) {
        const gapflush::GapFlushResult r = gauges.For(frame.bayer).Measure(frame.image, frame.background);
        return StreamResult{io::GapFlushToJson(r), io::GapFlushSummary(r), r, {}};
      },
      o.trigger == "range" ? RangeTrigger(combining, o.combine.value_or(5)) : Grouping());
}

void Run(const GapFlushCliOptions& o) {
  std::vector<std::string> inputs = o.images;
  inputs.insert(inputs.end(), o.backgrounds.begin(), o.backgrounds.end());
  if (!o.overlay.empty()) RequireOutputPath(o.overlay, inputs, "--overlay");
  const Sensor sensor = LoadSensorArgument(o.sensor);
  const gapflush::GapFlushOptions options = ToOptions(o);
  if (!o.stream.source.empty() || IsStream(o.images, o.each)) {
    RunStream(o, sensor, options);
    return;
  }
  if (o.images.empty()) throw Error("give the image(s) to measure, or a stream with --source");
  if (o.trigger != "each") throw Error("--trigger is for a stream (--source, a video or --each)");
  if (o.combine) throw Error("--combine is for a stream with --trigger range; the images given here are all combined into one result");
  RequireNoStreamOptions(o.stream);
  const gapflush::GapFlushGauge gauge(sensor, options);
  if (!o.backgrounds.empty() && o.backgrounds.size() != o.images.size()) {
    throw Error("give one --background per image (" + std::to_string(o.images.size()) + " images, " +
                std::to_string(o.backgrounds.size()) + " backgrounds)");
  }
  std::vector<cv::Mat> images, backgrounds;
  for (const std::string& path : o.images) images.push_back(ReadImage(path));
  for (const std::string& path : o.backgrounds) backgrounds.push_back(ReadImage(path));
  const gapflush::GapFlushResult result = images.size() == 1 ? gauge.Measure(images[0], backgrounds.empty() ? cv::Mat() : backgrounds[0])
                                                             : gauge.Measure(images, backgrounds);
  if (!o.overlay.empty()) {
    cv::Mat canvas = io::OverlayCanvas(images[0]);
    io::DrawGapFlush(&canvas, result);
    WriteImage(o.overlay, canvas);
  }
  if (o.json) {
    PrintJson(io::GapFlushToJson(result));
  } else {
    std::printf("%s\n", io::GapFlushSummary(result).c_str());
  }
  if (!o.truth.empty()) PrintAgainstTruth(result, o.truth);
}

}  // namespace

void AddGapFlushCommand(CLI::App& app) {
  auto o = std::make_shared<GapFlushCliOptions>();
  CLI::App* command = app.add_subcommand("gapflush", "Measure the gap and flush between two panels");
  command->add_option("images", o->images, "image(s) of one joint, several combined with outliers discarded; or a video");
  command->add_flag("--each", o->each, "measure every image on its own (a video always is): one result per frame");
  AddThreadsOption(command, &o->stream.threads);
  AddSourceOptions(command, &o->stream);
  command->add_option("--trigger", o->trigger, "in a stream: each (every frame), or range (only with the joint in the working range, K frames combined)")
      ->capture_default_str();
  command->add_option("--combine", o->combine, "with --trigger range: frames combined into one result, K (default 5)")->check(CLI::Range(1, 100));
  command->add_option("--sensor", o->sensor, "sensor.yaml or a built-in sensor")->capture_default_str();
  command->add_option("--background", o->backgrounds, "laser-off image to subtract (repeat once per image)")
      ->expected(1)
      ->allow_extra_args(false)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  command->add_option("--reference", o->reference, "reference panel: left or right (of the image)")->capture_default_str();
  command->add_option("--edge", o->edge, "edge shape: sharp, or radius=R for rounded edges of radius R mm")->capture_default_str();
  command->add_option("--window", o->window, "surface window on each panel, 1…100 mm (default 12)");
  command->add_option("--nominal-gap", o->nominal_gap, "nominal gap, −1000…1000 mm; with --tol-gap: a pass/fail verdict");
  command->add_option("--tol-gap", o->tol_gap, "gap tolerance, in (0, 1000] mm");
  command->add_option("--nominal-flush", o->nominal_flush, "nominal flush, −1000…1000 mm; with --tol-flush");
  command->add_option("--tol-flush", o->tol_flush, "flush tolerance, in (0, 1000] mm");
  command->add_flag("--no-range-check", o->no_range_check, "measure even outside the sensor's working range");
  command->add_option("--overlay", o->overlay, "write a PNG with the stripes, edge points and values");
  command->add_option("--truth", o->truth, "a simulator truth.json: print the errors against it");
  command->add_flag("--json", o->json, "print one JSON object");
  command->footer("Definitions of gap, flush and the edge points: docs/gapflush.md");
  command->callback([o] { Run(*o); });
}

}  // namespace monosl::cli
