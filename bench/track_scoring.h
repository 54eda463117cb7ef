#pragma once

// What the tracking benchmarks share: the trackers under test (monosl's
// fusion and single cues, OpenCV's CamShift as in its demo) and the scoring
// of a run against a sequence's truth (the simulator's `ball_sequence` form).
#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <memory>
#include <string>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <vector>

#include "monosl/track/tracker.h"

namespace monosl::bench {

constexpr double kHitPx = 5.0;
constexpr double kVisible = 0.5;  // frames with at least half the rim in view are scored
constexpr double kFarRadii = 3.0;  // a position this many target radii off, reported as found, is on something else

struct Position {
  bool found = false;
  Eigen::Vector2d centre{0, 0};
  std::string note;  // what the tracker says about the frame, for --explain
};

inline bool explain = false;  // print the frames reported far from the target

// A tracker under test: initialised on frame 0's true circle, then fed frames.
struct Method {
  const char* name;
  std::function<void(const cv::Mat&, const circles::Circle&)> init;
  std::function<Position(const cv::Mat&)> step;
};

inline Method Ours(const char* name, bool colour, bool shape) {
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
            char note[160];
            std::snprintf(note, sizeof note, "%s ρ colour %.2f shape %.2f axis %.2f r %.1f %s", track::ToString(s.mode), s.rho_colour, s.rho_shape,
                          s.axis_ratio, s.radius, s.reason.c_str());
            return Position{s.found, s.centre, note};
          }};
}

// OpenCV's camshiftdemo: 16-bin hue histogram with S ≥ 30, V in [10, 256),
// back-projection masked the same way, CamShift; a collapsed window is
// widened as the demo does.
inline Method CamShift() {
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
  int frames = 0, visible = 0, hits = 0;
  int on_other = 0;       // frames reported on another object (a distractor or lookalike) as the target
  int longest_other = 0;  // … the longest run of them
  int far = 0;            // frames reported found more than kFarRadii target radii from it
  std::vector<int> reacquire;  // frames after each full occlusion until the centre is within kHitPx again (−1: never)
  double total_ms = 0;         // time spent in the tracker
  double MsPerFrame() const { return frames ? total_ms / frames : 0.0; }

  void Add(const Outcome& o) {
    frames += o.frames;
    visible += o.visible;
    hits += o.hits;
    on_other += o.on_other;
    longest_other = std::max(longest_other, o.longest_other);
    far += o.far;
    reacquire.insert(reacquire.end(), o.reacquire.begin(), o.reacquire.end());
    total_ms += o.total_ms;
  }
};

// Whether a reported position lies on another object than the target.
inline bool OnAnotherObject(const Eigen::Vector2d& reported, const nlohmann::json& frame, const nlohmann::json& distractors) {
  const Eigen::Vector2d target(frame["x"].get<double>(), frame["y"].get<double>());
  const double r = frame["r"].get<double>();
  if ((reported - target).norm() <= std::max(2 * kHitPx, r)) return false;
  auto near = [&](const nlohmann::json& o) {
    return (reported - Eigen::Vector2d(o["x"].get<double>(), o["y"].get<double>())).norm() <= o["r"].get<double>();
  };
  return std::any_of(frame["lookalikes"].begin(), frame["lookalikes"].end(), near) ||
         std::any_of(distractors.begin(), distractors.end(), near);
}

// Scores the positions a tracker reported for frames 1… (positions[k − 1] for frame k).
inline Outcome Score(const std::vector<Position>& positions, const nlohmann::json& truth, const std::vector<int>& occlusion_ends) {
  Outcome out;
  const auto& frames = truth["frames"];
  std::vector<double> error(frames.size(), 1e9);
  int other_run = 0;
  for (size_t k = 1; k < frames.size() && k - 1 < positions.size(); ++k) {
    const Position& p = positions[k - 1];
    const Eigen::Vector2d centre(frames[k]["x"].get<double>(), frames[k]["y"].get<double>());
    ++out.frames;
    if (p.found) error[k] = (p.centre - centre).norm();
    const bool other = p.found && OnAnotherObject(p.centre, frames[k], truth["distractors"]);
    out.on_other += other;
    other_run = other ? other_run + 1 : 0;
    out.longest_other = std::max(out.longest_other, other_run);
    const bool far = p.found && error[k] > kFarRadii * frames[k]["r"].get<double>();
    out.far += far;
    if (explain && (far || (p.found && error[k] > kHitPx && frames[k]["visible"].get<double>() >= kVisible))) {
      std::printf("    frame %3zu: reported (%.1f, %.1f), %.1f px off%s (visible %.2f): %s\n", k, p.centre.x(), p.centre.y(), error[k], far ? " FAR" : "",
                  frames[k]["visible"].get<double>(), p.note.c_str());
    }
    if (frames[k]["visible"].get<double>() >= kVisible) {
      ++out.visible;
      out.hits += error[k] <= kHitPx;
    }
  }
  for (int end : occlusion_ends) {
    int first_visible = end;
    while (first_visible < static_cast<int>(frames.size()) && frames[first_visible]["visible"].get<double>() < kVisible) ++first_visible;
    int at = first_visible;
    while (at < static_cast<int>(frames.size()) && error[at] > kHitPx) ++at;
    out.reacquire.push_back(at < static_cast<int>(frames.size()) ? at - first_visible : -1);
  }
  return out;
}

// Runs a tracker through the frames, timing each step.
inline Outcome Run(Method& method, const std::vector<cv::Mat>& images, const nlohmann::json& truth, const std::vector<int>& occlusion_ends) {
  const auto& frames = truth["frames"];
  circles::Circle start;
  start.centre = Eigen::Vector2d(frames[0]["x"].get<double>(), frames[0]["y"].get<double>());
  start.radius = frames[0]["r"].get<double>();
  method.init(images[0], start);
  std::vector<Position> positions;
  double total_ms = 0;
  for (size_t k = 1; k < images.size(); ++k) {
    const auto t0 = std::chrono::steady_clock::now();
    positions.push_back(method.step(images[k]));
    total_ms += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  }
  Outcome out = Score(positions, truth, occlusion_ends);
  out.total_ms = total_ms;
  return out;
}

}  // namespace monosl::bench
