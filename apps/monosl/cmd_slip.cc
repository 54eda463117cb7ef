// monosl slip — slippage of a grasped object, frame by frame (thesis ch. 4).
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>

#include "cli_util.h"
#include "frame_stream.h"
#include "monosl/core/file_checks.h"
#include "monosl/core/image_file.h"
#include "monosl/sinks/line_sink.h"
#include "monosl/io/overlay.h"
#include "monosl/io/slip_output.h"
#include "monosl/slip/face_pose.h"
#include "monosl/slip/features.h"
#include "monosl/slip/slip_tracker.h"

namespace monosl::cli {
namespace {

struct SlipCliOptions {
  std::vector<std::string> inputs;
  StreamOptions stream;  // --source, --max-frames, --duration
  std::string sensor = "slip";
  double threshold = 0.5;
  bool json = false;
  std::string udp, serial, overlay_dir, truth;
};

// Frames of a simulator truth file, to print errors against.
nlohmann::json LoadTruthFrames(const std::string& path) {
  const nlohmann::json truth = ReadTruthFile(path);
  if (!truth.contains("frames") || !truth["frames"].is_array()) throw Error(path + ": has no slip frames (make it with `monosl simulate slip_sequence`)");
  return truth["frames"];
}

void Run(const SlipCliOptions& o) {
  const Sensor sensor = LoadSensorArgument(o.sensor);
  if (sensor.plane_count() != 1) {
    throw Error("slip sensing needs a one-line sensor; " + o.sensor + " has " + std::to_string(sensor.plane_count()) +
                " laser planes (render slip frames with --sensor slip, or give the gripper's sensor file)");
  }
  slip::SlipTracker tracker(o.threshold);
  std::vector<std::unique_ptr<sinks::LineSink>> sinks;
  if (!o.udp.empty()) sinks.push_back(sinks::OpenUdpSink(o.udp));
  if (!o.serial.empty()) sinks.push_back(sinks::OpenSerialSink(o.serial));
  if (!o.overlay_dir.empty()) PrepareOutputFolder(o.overlay_dir, "--overlay-dir");
  const nlohmann::json truth = o.truth.empty() ? nlohmann::json() : LoadTruthFrames(o.truth);

  SequentialFrames frames(o.inputs, o.stream);
  acquire::Frame next;
  cv::Mat frame;
  double sum_sq = 0, worst = 0;
  int measured = 0, events = 0, true_events = 0, missed = 0, false_events = 0, count = 0;
  while (frames.Next(&next)) {
    frame = next.image;
    const slip::SlipFeatures features = slip::DetectSlipFeatures(frame, sensor);
    const slip::FacePose pose = slip::EstimateFacePose(features, sensor);
    const slip::SlipReading reading = tracker.Update(pose);
    ++count;
    const nlohmann::json line = io::SlipReadingToJson(reading, pose);
    if (o.json) {
      PrintJson(line);
    } else {
      std::printf("%s\n", io::SlipReadingSummary(reading).c_str());
    }
    std::fflush(stdout);
    for (auto& sink : sinks) {
      if (!sink->Send(line.dump())) std::cerr << "monosl: warning: " << sink->description() << ": " << sink->error() << "\n";
    }
    if (!o.overlay_dir.empty()) {
      cv::Mat canvas = io::OverlayCanvas(frame);
      io::DrawSlipFeatures(&canvas, features, reading);
      char name[32];
      std::snprintf(name, sizeof name, "frame_%04d.png", reading.frame);
      WriteImage((std::filesystem::path(o.overlay_dir) / name).string(), canvas);
    }
    events += reading.event;
    if (!truth.is_null() && reading.frame < static_cast<int>(truth.size())) {
      const nlohmann::json& t = truth[reading.frame];
      const std::string where = o.truth + " frame " + std::to_string(reading.frame);
      const bool event = TruthFlag(t, "event", where);
      true_events += event;
      if (reading.measured) {
        const double error = reading.slip_mm - TruthNumber(t, "slip_mm", where);
        sum_sq += error * error;
        worst = std::max(worst, std::abs(error));
        ++measured;
        missed += event && !reading.event;
        false_events += !event && reading.event;
      } else {
        missed += event;
      }
    }
  }
  if (count == 0) throw Error("no frames to measure");
  if (!truth.is_null()) {
    std::fprintf(stderr, "against the truth: %d of %d frames measured, slip error rms %.4f mm, max %.4f mm; "
                         "events %d of %d found, %d missed, %d false\n",
                 measured, count, measured ? std::sqrt(sum_sq / measured) : NAN, worst, true_events - missed, true_events, missed,
                 false_events);
  }
}

}  // namespace

void AddSlipCommand(CLI::App& app) {
  auto o = std::make_shared<SlipCliOptions>();
  CLI::App* command = app.add_subcommand("slip", "Follow a grasped object's slip from a partly visible rectangle and one laser line");
  command->add_option("inputs", o->inputs, "frames (images, in order) or one video");
  AddSourceOptions(command, &o->stream);
  command->add_option("--sensor", o->sensor, "sensor.yaml or a built-in sensor")->capture_default_str();
  command->add_option("--threshold", o->threshold, "a per-frame increment above this is a slip event, > 0 mm")->capture_default_str();
  command->add_flag("--json", o->json, "one JSON line per frame");
  command->add_option("--udp", o->udp, "also send each frame's JSON line to host:port (UDP)");
  command->add_option("--serial", o->serial, "also send it to a serial device, device[:baud] (default 115200)");
  command->add_option("--overlay-dir", o->overlay_dir, "write a PNG per frame with the features found");
  command->add_option("--truth", o->truth, "a simulator truth.json: print the errors against it");
  command->footer("Slip is the motion of the middle of the rectangle's visible edge along the object's face; "
                  "fields in docs/formats.md");
  command->callback([o] { Run(*o); });
}

}  // namespace monosl::cli
