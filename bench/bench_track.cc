// Circular object tracking on simulated 640×480 sequences (thesis 3.3): a
// yellow disc moving over clutter and circles of other colours, with full
// occlusions, a drastic illumination change and a viewpoint change that
// flattens it to an ellipse; then lookalikes (discs of the target's colour
// family and size) crossing its path, the target turned to an ellipse of
// 0.5 among them, dimmed to 0.3 under a colour cast, and moving up to 40 px
// a frame with motion blur. Fusion of colour and shape against colour only
// (OpenCV's CamShift, as in its demo) and shape only, same frames. Besides
// the hits: the longest run of frames in which a tracker reports a position
// on another object (a distractor or lookalike) as the target.
//   build/bench/bench_track [frames=300] [--fusion] [--kind TEXT]
// --fusion runs monosl's fusion alone; --kind only the sequences whose name holds TEXT.
#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <string>

#include "monosl/sim/flat_scenes.h"
#include "monosl/track/tracker.h"
#include "timing.h"

using namespace monosl;

namespace {

constexpr double kHitPx = 5.0;
constexpr double kVisible = 0.5;  // frames with at least half the rim in view are scored

struct Position {
  bool found = false;
  Eigen::Vector2d centre{0, 0};
};

// A tracker under test: initialised on frame 0's true circle, then fed frames.
struct Method {
  const char* name;
  std::function<void(const cv::Mat&, const circles::Circle&)> init;
  std::function<Position(const cv::Mat&)> step;
};

Method Ours(const char* name, bool colour, bool shape) {
  auto tracker = std::make_shared<std::unique_ptr<track::CircleTracker>>();
  return {name,
          [=](const cv::Mat& frame, const circles::Circle& c) {
            track::TrackerOptions o;
            o.use_colour = colour;
            o.use_shape = shape;
            *tracker = std::make_unique<track::CircleTracker>(o);
            (*tracker)->Initialise(frame, c);
          },
          [=](const cv::Mat& frame) {
            const track::TrackState s = (*tracker)->Update(frame);
            return Position{s.found, s.centre};
          }};
}

// OpenCV's camshiftdemo: 16-bin hue histogram with S ≥ 30, V in [10, 256),
// back-projection masked the same way, CamShift; a collapsed window is
// widened as the demo does.
Method CamShift() {
  struct State {
    cv::Mat hist;
    cv::Rect window;
  };
  auto state = std::make_shared<State>();
  auto mask_of = [](const cv::Mat& hsv) {
    cv::Mat mask;
    cv::inRange(hsv, cv::Scalar(0, 30, 10), cv::Scalar(180, 256, 256), mask);
    return mask;
  };
  return {"colour only (cv::CamShift)",
          [=](const cv::Mat& frame, const circles::Circle& c) {
            cv::Mat hsv;
            cv::cvtColor(frame, hsv, cv::COLOR_BGR2HSV);
            const cv::Mat mask = mask_of(hsv);
            state->window = cv::Rect(static_cast<int>(c.centre.x() - c.radius), static_cast<int>(c.centre.y() - c.radius),
                                     static_cast<int>(2 * c.radius), static_cast<int>(2 * c.radius)) &
                            cv::Rect(0, 0, frame.cols, frame.rows);
            const int channels[] = {0}, size[] = {16};
            const float range[] = {0, 180};
            const float* ranges[] = {range};
            cv::Mat roi = hsv(state->window), roi_mask = mask(state->window);
            cv::calcHist(&roi, 1, channels, roi_mask, state->hist, 1, size, ranges);
            cv::normalize(state->hist, state->hist, 0, 255, cv::NORM_MINMAX);
          },
          [=](const cv::Mat& frame) {
            cv::Mat hsv, back;
            cv::cvtColor(frame, hsv, cv::COLOR_BGR2HSV);
            const int channels[] = {0};
            const float range[] = {0, 180};
            const float* ranges[] = {range};
            cv::calcBackProject(&hsv, 1, channels, state->hist, back, ranges);
            back &= mask_of(hsv);
            const cv::RotatedRect box = cv::CamShift(back, state->window, cv::TermCriteria(cv::TermCriteria::EPS | cv::TermCriteria::COUNT, 10, 1));
            if (state->window.area() <= 1) {
              const int r = (std::min(back.cols, back.rows) + 5) / 6;
              state->window = cv::Rect(state->window.x - r, state->window.y - r, 2 * r, 2 * r) & cv::Rect(0, 0, back.cols, back.rows);
            }
            return Position{box.size.area() > 0, Eigen::Vector2d(box.center.x, box.center.y)};
          }};
}

struct Outcome {
  int visible = 0, hits = 0;
  int longest_other = 0;  // frames in a row reported on another object as the target
  std::vector<int> reacquire;  // frames after each full occlusion until the centre is within kHitPx again (−1: never)
  double ms_per_frame = 0;
};

// Whether a reported position lies on another object than the target.
bool OnAnotherObject(const Eigen::Vector2d& reported, const nlohmann::json& frame, const nlohmann::json& distractors) {
  const Eigen::Vector2d target(frame["x"].get<double>(), frame["y"].get<double>());
  const double r = frame["r"].get<double>();
  if ((reported - target).norm() <= std::max(2 * kHitPx, r)) return false;
  auto near = [&](const nlohmann::json& o) {
    return (reported - Eigen::Vector2d(o["x"].get<double>(), o["y"].get<double>())).norm() <= o["r"].get<double>();
  };
  return std::any_of(frame["lookalikes"].begin(), frame["lookalikes"].end(), near) ||
         std::any_of(distractors.begin(), distractors.end(), near);
}

Outcome Run(Method& method, const sim::FlatSimulation& s, const std::vector<int>& occlusion_ends) {
  Outcome out;
  const auto& truth = s.truth["frames"];
  circles::Circle start;
  start.centre = Eigen::Vector2d(truth[0]["x"].get<double>(), truth[0]["y"].get<double>());
  start.radius = truth[0]["r"].get<double>();
  method.init(s.images[0], start);
  std::vector<double> error(s.images.size(), 1e9);
  std::vector<double> times;
  int other_run = 0;
  for (size_t k = 1; k < s.images.size(); ++k) {
    const auto t0 = std::chrono::steady_clock::now();
    const Position p = method.step(s.images[k]);
    times.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    const Eigen::Vector2d centre(truth[k]["x"].get<double>(), truth[k]["y"].get<double>());
    if (p.found) error[k] = (p.centre - centre).norm();
    other_run = p.found && OnAnotherObject(p.centre, truth[k], s.truth["distractors"]) ? other_run + 1 : 0;
    out.longest_other = std::max(out.longest_other, other_run);
    if (truth[k]["visible"].get<double>() >= kVisible) {
      ++out.visible;
      out.hits += error[k] <= kHitPx;
    }
  }
  for (int end : occlusion_ends) {
    int first_visible = end;
    while (first_visible < static_cast<int>(truth.size()) && truth[first_visible]["visible"].get<double>() < kVisible) ++first_visible;
    int at = first_visible;
    while (at < static_cast<int>(truth.size()) && error[at] > kHitPx) ++at;
    out.reacquire.push_back(at < static_cast<int>(truth.size()) ? at - first_visible : -1);
  }
  std::sort(times.begin(), times.end());
  out.ms_per_frame = 0;
  for (double t : times) out.ms_per_frame += t;
  out.ms_per_frame /= times.size();
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  int frames = 300;
  bool fusion_only = false;
  std::string kind;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--fusion") {
      fusion_only = true;
    } else if (arg == "--kind" && i + 1 < argc) {
      kind = argv[++i];
    } else if (std::atoi(arg.c_str()) > 0) {
      frames = std::atoi(arg.c_str());
    } else {
      std::fprintf(stderr, "bench_track: unknown argument %s (see the comment at the top of bench/bench_track.cc)\n", arg.c_str());
      return 2;
    }
  }
  cv::setNumThreads(1);
  struct Sequence {
    const char* name;
    std::map<std::string, std::string> parameters;
  };
  const std::vector<Sequence> sequences = {
      {"occlusions and clutter", {{"illumination", ""}, {"viewpoint", ""}}},
      {"drastic illumination change", {{"occlusions", ""}, {"viewpoint", ""}}},
      {"viewpoint change (ellipse 0.45)", {{"occlusions", ""}, {"illumination", ""}}},
      {"all of them", {}},
      {"lookalikes crossing", {{"occlusions", ""}, {"illumination", ""}, {"viewpoint", ""}, {"lookalikes", "3"}}},
      {"ellipse 0.5 among lookalikes", {{"occlusions", ""}, {"illumination", ""}, {"viewpoint", "90:120:0.5"}, {"lookalikes", "2"}}},
      {"dimmed to 0.3, colour cast", {{"occlusions", ""}, {"viewpoint", ""}, {"illumination", "90:120:0.3"}}},
      {"40 px a frame, motion blur", {{"occlusions", ""}, {"illumination", ""}, {"viewpoint", ""}, {"speed", "8"}, {"motion_blur", "0.5"}}},
      {"lookalikes, occlusions, dimming", {{"viewpoint", ""}, {"lookalikes", "2"}, {"illumination", "110:45:0.3"}}},
  };
  std::printf("%d-frame 640×480 sequences (ball_sequence, seeds 21–23 of each kind), one thread; hits: centre within %.0f px in frames "
              "with ≥ half the rim in view\n\n", frames, kHitPx);
  std::printf("%-32s %-36s | hits              | on another | re-acquired after occlusion (frames) | ms/frame\n", "sequence", "method");
  double fusion_ms = 0;
  int fusion_frames = 0;
  const std::vector<uint64_t> seeds = {21, 22, 23};
  for (const Sequence& q : sequences) {
    if (!kind.empty() && std::string(q.name).find(kind) == std::string::npos) continue;
    std::map<std::string, std::string> p = q.parameters;
    p["frames"] = std::to_string(frames);
    std::vector<int> ends;
    const std::string occlusions = p.count("occlusions") ? p["occlusions"] : "60:15,200:12";
    for (size_t at = 0; at < occlusions.size();) {
      const size_t comma = std::min(occlusions.find(',', at), occlusions.size());
      const std::string item = occlusions.substr(at, comma - at);
      const size_t colon = item.find(':');
      if (colon != std::string::npos) {
        const int end = std::stoi(item.substr(0, colon)) + std::stoi(item.substr(colon + 1));
        if (end < frames) ends.push_back(end);
      }
      at = comma + 1;
    }
    std::vector<Method> methods = {Ours("fusion (monosl)", true, true), CamShift(), Ours("shape only (monosl CCDA)", false, true),
                                   Ours("colour only (monosl, with recovery)", true, false)};
    if (fusion_only) methods.resize(1);
    std::vector<Outcome> totals(methods.size());
    for (uint64_t seed : seeds) {
      const sim::FlatSimulation s = sim::BuildFlatScene("ball_sequence", p, seed);
      for (size_t m = 0; m < methods.size(); ++m) {
        const Outcome o = Run(methods[m], s, ends);
        totals[m].visible += o.visible;
        totals[m].hits += o.hits;
        totals[m].longest_other = std::max(totals[m].longest_other, o.longest_other);
        totals[m].reacquire.insert(totals[m].reacquire.end(), o.reacquire.begin(), o.reacquire.end());
        totals[m].ms_per_frame += o.ms_per_frame / seeds.size();
      }
    }
    for (size_t m = 0; m < methods.size(); ++m) {
      const Outcome& o = totals[m];
      std::string re;
      for (int r : o.reacquire) re += (re.empty() ? "" : ", ") + (r < 0 ? std::string("never") : std::to_string(r));
      if (re.empty()) re = "–";
      std::printf("%-32s %-36s | %5.1f %% (%3d/%3d) | %4d       | %-36s | %6.3f\n", q.name, methods[m].name,
                  100.0 * o.hits / std::max(1, o.visible), o.hits, o.visible, o.longest_other, re.c_str(), o.ms_per_frame);
      std::fflush(stdout);
      if (m == 0) {
        fusion_ms += o.ms_per_frame * frames * seeds.size();
        fusion_frames += frames * seeds.size();
      }
    }
    std::printf("\n");
  }
  std::printf("fusion speed over all sequences: %.3f ms/frame = %.0f frames/s (target ≥ 500)\n", fusion_ms / fusion_frames,
              1000.0 * fusion_frames / fusion_ms);
  std::printf("targets: hits ≥ 95 %% in every kind; never more than 5 frames in a row on another object\n");
  return 0;
}
