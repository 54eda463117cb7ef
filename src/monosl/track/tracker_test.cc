#include "monosl/track/tracker.h"

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "monosl/core/error.h"
#include "monosl/core/units.h"
#include "monosl/sim/flat_image.h"
#include "monosl/sim/flat_scenes.h"
#include "monosl/testing/photo_composite.h"
#include "monosl/track/hue_histogram.h"

namespace monosl::track {
namespace {

cv::Mat Hsv(const cv::Mat& bgr) {
  cv::Mat hsv;
  cv::cvtColor(bgr, hsv, cv::COLOR_BGR2HSV);
  return hsv;
}

TEST(HueHistogram, BhattacharyyaOfSameDisjointAndGrey) {
  const cv::Mat yellow(20, 20, CV_8UC3, cv::Scalar(20, 200, 230)), blue(20, 20, CV_8UC3, cv::Scalar(220, 60, 20));
  const cv::Mat grey(20, 20, CV_8UC3, cv::Scalar(128, 128, 128));
  const HueOptions o;
  const HueHistogram y = HueHistogram::FromHsv(Hsv(yellow), cv::Mat(), o), b = HueHistogram::FromHsv(Hsv(blue), cv::Mat(), o);
  EXPECT_NEAR(y.Bhattacharyya(y), 1.0, 1e-12);
  EXPECT_NEAR(y.Bhattacharyya(b), 0.0, 1e-12);
  const HueHistogram g = HueHistogram::FromHsv(Hsv(grey), cv::Mat(), o);
  EXPECT_NEAR(g.colourless(), 1.0, 1e-12);  // grey has no hue
  EXPECT_NEAR(y.Bhattacharyya(g), 0.0, 1e-12);
  // Half yellow, half grey: ρ = √½ against pure yellow.
  cv::Mat half = yellow.clone();
  grey(cv::Rect(0, 0, 10, 20)).copyTo(half(cv::Rect(0, 0, 10, 20)));
  EXPECT_NEAR(y.Bhattacharyya(HueHistogram::FromHsv(Hsv(half), cv::Mat(), o)), std::sqrt(0.5), 1e-9);
  // The back-projection is high on the model's hue (its vote is shared
  // between two bins, read back between them: at least 0.83 of the peak)
  // and 0 elsewhere.
  const cv::Mat p = y.BackProject(Hsv(half), o);
  EXPECT_GE(p.at<uint8_t>(5, 15), 210);
  EXPECT_EQ(p.at<uint8_t>(5, 2), 0);
}

TEST(TrackerOptions, HueBinsOutOfRangeAreRefusedByName) {
  TrackerOptions options;
  EXPECT_NO_THROW(options.Check());
  options.hue.bins = 400;
  try {
    options.Check();
    FAIL() << "400 hue bins accepted";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "hue options: bins must be 4…180, got 400");
  }
}

// A 320×240 version of the benchmark's sequences, short.
sim::FlatSimulation Sequence(const std::map<std::string, std::string>& events, int frames, uint64_t seed = 3) {
  std::map<std::string, std::string> p = {{"width", "320"}, {"height", "240"}, {"radius", "14"}, {"frames", std::to_string(frames)},
                                          {"occlusions", ""}, {"illumination", ""}, {"viewpoint", ""}, {"clutter", "6"}, {"distractors", "3"}};
  for (const auto& [k, v] : events) p[k] = v;
  return sim::BuildFlatScene("ball_sequence", p, seed);
}

circles::Circle TruthCircle(const sim::FlatSimulation& s, int k) {
  circles::Circle c;
  c.centre = Eigen::Vector2d(s.truth["frames"][k]["x"].get<double>(), s.truth["frames"][k]["y"].get<double>());
  c.radius = s.truth["frames"][k]["r"].get<double>();
  return c;
}

struct TrackRun {
  std::vector<TrackState> states;
  std::vector<double> errors;  // NaN where nothing was found
  double HitRate(const sim::FlatSimulation& s, int from, int to, double px) const {
    int hits = 0, visible = 0;
    for (int k = from; k < to; ++k) {
      if (s.truth["frames"][k]["visible"].get<double>() < 0.5) continue;
      ++visible;
      hits += std::isfinite(errors[k]) && errors[k] <= px;
    }
    return visible ? static_cast<double>(hits) / visible : 0.0;
  }
};

TrackRun Track(const sim::FlatSimulation& s, TrackerOptions options = {}) {
  CircleTracker tracker(options);
  tracker.Initialise(s.images[0], TruthCircle(s, 0));
  TrackRun r;
  r.states.emplace_back();
  r.errors.push_back(0.0);
  for (size_t k = 1; k < s.images.size(); ++k) {
    r.states.push_back(tracker.Update(s.images[k]));
    const TrackState& st = r.states.back();
    r.errors.push_back(st.found ? (st.centre - TruthCircle(s, k).centre).norm() : NAN);
  }
  return r;
}

TEST(CircleTracker, FollowsTheTargetThroughClutter) {
  const sim::FlatSimulation s = Sequence({}, 60);
  const TrackRun r = Track(s);
  EXPECT_GE(r.HitRate(s, 1, 60, 3.0), 0.95);
  for (size_t k = 1; k < r.states.size(); ++k) {
    EXPECT_EQ(r.states[k].mode, Mode::kTrack) << k;
    EXPECT_NEAR(r.states[k].radius, 14.0, 1.5) << k;
  }
}

TEST(CircleTracker, DeclaresTheLossInAFullOcclusionAndRecoversAfterIt) {
  const sim::FlatSimulation s = Sequence({{"occlusions", "20:10"}}, 60);
  const TrackRun r = Track(s);
  bool lost = false, detected = false;
  for (int k = 12; k < 30; ++k) {  // the board slides in over the 8 frames before 20
    lost = lost || r.states[k].lost;
    detected = detected || r.states[k].mode == Mode::kDetect;
  }
  EXPECT_TRUE(lost);
  EXPECT_TRUE(detected);
  // Back on the target within 10 frames of it being half in view again.
  int visible_again = 30;
  while (s.truth["frames"][visible_again]["visible"].get<double>() < 0.5) ++visible_again;
  int reacquired = visible_again;
  while (reacquired < 60 && !(std::isfinite(r.errors[reacquired]) && r.errors[reacquired] <= 5.0)) ++reacquired;
  EXPECT_LE(reacquired - visible_again, 10);
  EXPECT_GE(r.HitRate(s, reacquired, 60, 5.0), 0.95);
}

// The disc turns away until its outline is an ellipse of axis ratio 0.5
// (frames 10–40, 0.5 from 17 to 33) and back: followed all the way, its
// ellipse in the output. A rim this flat is no circle for a detector.
TEST(CircleTracker, FollowsADiscFlatteningToHalfItsWidth) {
  const sim::FlatSimulation s = Sequence({{"viewpoint", "10:30:0.5"}}, 50);
  const TrackRun r = Track(s);
  EXPECT_GE(r.HitRate(s, 1, 50, 3.0), 0.95);
  double flattest = 1;
  for (int k = 1; k < 50; ++k) {
    const TrackState& st = r.states[k];
    ASSERT_TRUE(st.found) << k << ": " << st.reason;
    const double truth = s.truth["frames"][k]["axis_ratio"].get<double>();
    EXPECT_NEAR(st.axis_ratio, truth, 0.06) << k;
    EXPECT_NEAR(st.radius, 14.0, 1.5) << k;  // the major half-axis stays the disc's radius
    if (truth < 0.9) EXPECT_NEAR(std::remainder(st.angle_deg - 20.0, 180.0), 0.0, 6.0) << k;  // the scene's major axis lies at 20°
    flattest = std::min(flattest, truth);
  }
  ASSERT_LT(flattest, 0.51);
}

// A drastic change of light, dim and bluish: undoing the light's change
// takes the cast out, so the hue model still fits and colour alone holds.
TEST(CircleTracker, TheHueSurvivesADimmingUnderAColourCast) {
  TrackerOptions colour_only;
  colour_only.use_shape = false;
  const sim::FlatSimulation s = Sequence({{"illumination", "15:30:0.3"}}, 50);
  EXPECT_GE(Track(s, colour_only).HitRate(s, 15, 45, 5.0), 0.9);
  EXPECT_GE(Track(s).HitRate(s, 15, 45, 5.0), 0.95);
}

// Discs of the target's colour family and size cross its path: the tracker
// stays on the target, or says it is lost, but never follows a lookalike.
TEST(CircleTracker, ALookalikeCrossingTheTargetDoesNotStealTheTrack) {
  const int frames = 120;
  const sim::FlatSimulation s = Sequence({{"lookalikes", "2"}, {"speed", "2"}}, frames, 1);
  const TrackRun r = Track(s);
  int closest_frame = 0, run = 0, longest = 0;
  double closest = 1e9;
  for (int k = 1; k < frames; ++k) {
    bool on_lookalike = false;
    for (const nlohmann::json& l : s.truth["frames"][k]["lookalikes"]) {
      const Eigen::Vector2d lookalike(l["x"].get<double>(), l["y"].get<double>());
      const double apart = (lookalike - TruthCircle(s, k).centre).norm();
      if (apart < closest) {
        closest = apart;
        closest_frame = k;
      }
      on_lookalike = on_lookalike || (r.states[k].found && (r.states[k].centre - lookalike).norm() < 14.0 && r.errors[k] > 10.0);
    }
    run = on_lookalike ? run + 1 : 0;
    longest = std::max(longest, run);
  }
  ASSERT_LT(closest, 14.0) << "a lookalike must cross the target in this sequence";
  ASSERT_LT(closest_frame, frames - 20) << "… early enough to see the tracker after it";
  EXPECT_EQ(longest, 0);
  EXPECT_GE(r.HitRate(s, 1, frames, 5.0), 0.9);
  EXPECT_GE(r.HitRate(s, closest_frame + 10, frames, 5.0), 0.95);  // and back on it after the crossing
}

// On a real photograph, a ball of the target's colour family (hue 10–20°
// off) passes through the target's place while a board hides it. The
// tracker must say it is lost rather than report the lookalike, and never
// report a position away from the target.
TEST(CircleTracker, ALookalikeTakingOverDuringAnOcclusionGivesLost) {
  const cv::Mat photo = cv::imread(std::string(MONOSL_OPENCV_SAMPLES) + "/building.jpg", cv::IMREAD_COLOR);
  ASSERT_FALSE(photo.empty()) << "opencv-doc's sample images are missing (scripts/install-deps installs them)";
  testing::CompositeSequenceOptions o;
  o.size = cv::Size(320, 240);
  o.frames = 70;
  o.radius_px = {12, 15};
  o.top_speed_px = 3;
  o.occlusions = 1;
  o.occlusion_frames = {12, 12};
  o.takeover = true;
  o.distractors = 2;
  o.rectangles = 4;
  o.bars = 2;
  const testing::CompositeSequence s = testing::ComposeSequence(photo, o, 7);
  const nlohmann::json& frames = s.truth["frames"];
  auto truth = [&](int k) { return Eigen::Vector2d(frames[k]["x"].get<double>(), frames[k]["y"].get<double>()); };
  circles::Circle start;
  start.centre = truth(0);
  start.radius = frames[0]["r"].get<double>();
  CircleTracker tracker;
  tracker.Initialise(s.frames[0], start);
  const int first = s.truth["occlusions"][0][0].get<int>(), last = s.truth["occlusions"][0][1].get<int>();
  bool lookalike_near = false, lost = false;
  for (int k = 1; k < o.frames; ++k) {
    const TrackState st = tracker.Update(s.frames[k]);
    const bool hidden = k >= first && k <= last;
    for (const nlohmann::json& l : frames[k]["lookalikes"]) {
      const Eigen::Vector2d at(l["x"].get<double>(), l["y"].get<double>());
      lookalike_near = lookalike_near || (hidden && (at - truth(k)).norm() < start.radius);
    }
    lost = lost || st.lost;
    if (hidden) EXPECT_FALSE(st.found) << k << ": the target is hidden; reported at " << st.centre.transpose();
    if (st.found) EXPECT_LT((st.centre - truth(k)).norm(), start.radius) << k;
  }
  ASSERT_TRUE(lookalike_near) << "the lookalike must pass through the hidden target's place";
  EXPECT_TRUE(lost);
}

// Frames of a disc whose hue drifts by 36° (three bins) towards red. The
// disc is four rings of equal area, 6° of hue apart, so its histogram spans
// two bins and its likeness to a fixed model falls off gradually.
std::vector<cv::Mat> DriftingHue(int frames) {
  auto colour_of_hue = [](double hue_deg) {  // BGR, red to yellow for 0…60°
    return Eigen::Vector3d(0.1, 0.1 + 0.85 * hue_deg / 60.0, 0.95);
  };
  std::vector<cv::Mat> out;
  for (int k = 0; k < frames; ++k) {
    sim::FlatPicture picture;
    picture.width = 320;
    picture.height = 240;
    const double drift = 36.0 * k / (frames - 1);
    for (int ring = 0; ring < 4; ++ring) {
      sim::FlatShape disc;
      disc.centre = Eigen::Vector2d(100 + k, 120);
      const double r = 14.0 * std::sqrt(1.0 - ring / 4.0);
      disc.half_size = Eigen::Vector2d(r, r);
      disc.colour = colour_of_hue(40.0 + 6.0 * ring - drift);
      picture.shapes.push_back(disc);
    }
    out.push_back(sim::RenderFlat(picture, sim::FlatCamera(), 100 + k));
  }
  return out;
}

TEST(CircleTracker, ModelUpdatesFollowAGradualChangeOfColour) {
  const std::vector<cv::Mat> frames = DriftingHue(60);
  circles::Circle start;
  start.centre = Eigen::Vector2d(100, 120);
  start.radius = 14;
  struct Run {
    TrackState last;
    double worst_error = 0;  // px, over the frames reported found
  };
  auto run = [&](double rate) {
    TrackerOptions o;
    o.update_period = 2;
    o.update_rate = rate;
    CircleTracker tracker(o);
    tracker.Initialise(frames[0], start);
    Run r;
    for (size_t k = 1; k < frames.size(); ++k) {
      r.last = tracker.Update(frames[k]);
      if (r.last.found) r.worst_error = std::max(r.worst_error, (r.last.centre - Eigen::Vector2d(100.0 + k, 120)).norm());
    }
    return r;
  };
  // Learning, the model follows the colour to the end.
  const Run updated = run(0.3);
  EXPECT_TRUE(updated.last.found) << updated.last.reason;
  EXPECT_LT((updated.last.centre - Eigen::Vector2d(159, 120)).norm(), 1.0);
  EXPECT_GT(updated.last.rho_colour, 0.78);
  EXPECT_LT(updated.worst_error, 1.5);
  // Hardly learning, the colour ends up too far from the model: the target
  // is lost, and never reported anywhere else.
  const Run frozen = run(0.001);
  EXPECT_FALSE(frozen.last.found);
  EXPECT_LT(frozen.worst_error, 1.5);
}

TEST(CircleTracker, AutomaticStartAndPanTilt) {
  const sim::FlatSimulation s = Sequence({{"distractors", "0"}, {"clutter", "0"}}, 3);
  TrackerOptions o;
  o.focal_px = 300.0;
  CircleTracker tracker(o);
  const TrackState first = tracker.Update(s.images[0]);  // no target given: the best circle becomes it
  ASSERT_TRUE(first.found);
  EXPECT_LT((first.centre - TruthCircle(s, 0).centre).norm(), 1.0);
  const TrackState next = tracker.Update(s.images[1]);
  ASSERT_TRUE(next.found);
  EXPECT_NEAR(next.pan_deg, std::atan((next.centre.x() - 159.5) / 300.0) * kDegPerRad, 1e-9);
  EXPECT_NEAR(next.tilt_deg, std::atan((next.centre.y() - 119.5) / 300.0) * kDegPerRad, 1e-9);
}

TEST(CircleTracker, BadInputIsAClearError) {
  CircleTracker tracker;
  EXPECT_THROW(tracker.Update(cv::Mat::zeros(240, 320, CV_8U)), Error);  // needs colour
  const cv::Mat grey(240, 320, CV_8UC3, cv::Scalar(120, 120, 120));
  circles::Circle c;
  c.centre = Eigen::Vector2d(100, 100);
  c.radius = 20;
  EXPECT_THROW(tracker.Initialise(grey, c), Error);  // nothing coloured to learn
  c.centre = Eigen::Vector2d(400, 100);
  EXPECT_THROW(tracker.Initialise(grey, c), Error);  // outside the frame
  const sim::FlatSimulation s = Sequence({}, 2);
  tracker.Initialise(s.images[0], TruthCircle(s, 0));
  EXPECT_THROW(tracker.Update(cv::Mat::zeros(100, 100, CV_8UC3)), Error);  // the size changed
  TrackerOptions bad;
  bad.low_threshold = 0.9;
  bad.high_threshold = 0.5;
  EXPECT_THROW(CircleTracker{bad}, Error);
  TrackerOptions none;
  none.use_colour = none.use_shape = false;
  EXPECT_THROW(CircleTracker{none}, Error);
}

}  // namespace
}  // namespace monosl::track
