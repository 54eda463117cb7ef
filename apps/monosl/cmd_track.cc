// monosl track — follow a circular object through frames (thesis ch. 3).
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>

#include "cli_util.h"
#include "frame_stream.h"
#include "monosl/core/file_checks.h"
#include "monosl/core/image_file.h"
#include "monosl/io/overlay.h"
#include "monosl/io/track_output.h"
#include "monosl/track/tracker.h"

namespace monosl::cli {
namespace {

struct TrackCliOptions {
  std::vector<std::string> inputs;
  StreamOptions stream;  // --source, --max-frames, --duration
  std::string init, truth, overlay_dir, overlay_video;
  bool json = false, automatic = false;
  track::TrackerOptions tracker;
};

nlohmann::json LoadTruthFrames(const std::string& path) {
  const nlohmann::json truth = ReadTruthFile(path);
  if (!truth.contains("frames") || !truth["frames"].is_array() || truth["frames"].empty() || !truth["frames"][0].contains("r")) {
    throw Error(path + ": has no tracking frames (make it with `monosl simulate ball_sequence`)");
  }
  return truth["frames"];
}

// Where the tracker is judged right: within 5 px of the truth or a quarter of its radius.
double Tolerance(double radius) { return std::max(5.0, 0.25 * radius); }

void Run(const TrackCliOptions& o) {
  track::CircleTracker tracker(o.tracker);
  const nlohmann::json truth = o.truth.empty() ? nlohmann::json() : LoadTruthFrames(o.truth);
  if (!o.overlay_dir.empty()) PrepareOutputFolder(o.overlay_dir, "--overlay-dir");
  if (!o.overlay_video.empty()) RequireOutputPath(o.overlay_video, o.inputs, "--overlay-video");
  SequentialFrames frames(o.inputs, o.stream);
  acquire::Frame next;
  cv::VideoWriter video;
  cv::Mat frame;
  int count = 0, visible = 0, hits = 0, wrong = 0, invisible = 0, held_on_invisible = 0;
  while (frames.Next(&next)) {
    frame = next.image;
    if (frame.channels() == 4 && frame.depth() == CV_8U) cv::cvtColor(frame, frame, cv::COLOR_BGRA2BGR);  // PNGs with alpha
    if (frame.channels() != 3 || frame.depth() != CV_8U) {
      const std::string bits = frame.depth() == CV_8U ? "8-bit" : frame.depth() == CV_16U ? "16-bit" : "non-8-bit";
      throw Error("frame " + std::to_string(count) + ": tracking needs 8-bit colour frames; this one is " + bits + " with " +
                  std::to_string(frame.channels()) + " channel(s) (convert it to 8-bit BGR)");
    }
    if (count == 0 && !o.init.empty()) {
      const std::vector<double> v = ParseNumberList(o.init, "--init", 3);
      circles::Circle start;
      start.centre = Eigen::Vector2d(v[0], v[1]);
      start.radius = v[2];
      tracker.Initialise(frame, start);
    }
    const track::TrackState state = tracker.Update(frame);
    if (o.json) {
      PrintJson(io::TrackStateToJson(state));
    } else {
      std::printf("%s\n", io::TrackStateSummary(state).c_str());
    }
    std::fflush(stdout);
    if (!o.overlay_dir.empty() || !o.overlay_video.empty()) {
      cv::Mat canvas = io::OverlayCanvas(frame);
      io::DrawTrackState(&canvas, state);
      if (!o.overlay_dir.empty()) {
        char name[32];
        std::snprintf(name, sizeof name, "frame_%04d.png", count);
        WriteImage((std::filesystem::path(o.overlay_dir) / name).string(), canvas);
      }
      if (!o.overlay_video.empty()) {
        if (!video.isOpened()) {
          const bool avi = std::filesystem::path(o.overlay_video).extension() == ".avi";
          const int fourcc = avi ? cv::VideoWriter::fourcc('M', 'J', 'P', 'G') : cv::VideoWriter::fourcc('m', 'p', '4', 'v');
          video.open(o.overlay_video, fourcc, frames.source().frame_rate(), canvas.size());
          if (!video.isOpened()) throw Error(o.overlay_video + ": cannot write the video; use .avi or .mp4, or --overlay-dir for PNG frames");
        }
        video.write(canvas);
      }
    }
    if (!truth.is_null() && count < static_cast<int>(truth.size())) {
      const nlohmann::json& t = truth[count];
      const std::string where = o.truth + " frame " + std::to_string(count);
      const Eigen::Vector2d centre(TruthNumber(t, "x", where), TruthNumber(t, "y", where));
      if (TruthNumber(t, "visible", where) >= 0.5) {
        ++visible;
        if (state.found && (state.centre - centre).norm() <= Tolerance(TruthNumber(t, "r", where))) {
          ++hits;
        } else if (state.found) {
          ++wrong;
        }
      } else {
        ++invisible;
        held_on_invisible += state.found;
      }
    }
    ++count;
  }
  if (count == 0) throw Error("no frames to track");
  if (!truth.is_null()) {
    std::fprintf(stderr,
                 "against the truth: on target in %d of %d frames where it is at least half visible (%.1f %%), %d on something else; "
                 "%d of %d frames with it hidden still reported a position\n",
                 hits, visible, visible ? 100.0 * hits / visible : 0.0, wrong, held_on_invisible, invisible);
  }
}

}  // namespace

void AddTrackCommand(CLI::App& app) {
  auto o = std::make_shared<TrackCliOptions>();
  CLI::App* command = app.add_subcommand("track", "Follow a coloured circular object through frames, fusing colour and shape");
  command->add_option("inputs", o->inputs, "frames (8-bit colour images, in order) or one video");
  AddSourceOptions(command, &o->stream);
  CLI::Option* init =
      command->add_option("--init", o->init, "x,y,r of the target in the first frame (px)");
  command->add_flag("--auto", o->automatic, "take the first frame's best circle as the target (the default without --init)")->excludes(init);
  command->add_option("--focal", o->tracker.focal_px, "focal length (px) for pan/tilt; 0 = a 60° horizontal field of view")->capture_default_str();
  command->add_option("--low", o->tracker.low_threshold, "T_l, in (0, T_h): the colour model is updated while its likeness lies in [T_l, T_h]")
      ->capture_default_str();
  command->add_option("--high", o->tracker.high_threshold, "T_h, in (T_l, 1]")->capture_default_str();
  command->add_option("--min-colour-likeness", o->tracker.min_colour_likeness, "hue likeness (0…1) below which a region is not the target")
      ->capture_default_str();
  command->add_option("--update-period", o->tracker.update_period, "frames between model checks, 1…1000000")->capture_default_str();
  command->add_flag("--json", o->json, "one JSON line per frame");
  command->add_option("--overlay-dir", o->overlay_dir, "write a PNG per frame with the target drawn");
  command->add_option("--overlay-video", o->overlay_video, "write a video (.mp4 or .avi) with the target drawn");
  command->add_option("--truth", o->truth, "a simulator truth.json (ball_sequence): print the hit rate against it");
  command->footer("Fields in docs/formats.md (\"Tracking\").");
  command->callback([o] { Run(*o); });
}

}  // namespace monosl::cli
