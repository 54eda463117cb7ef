// Each JSON writer against a fixed expected object: the keys, their order-free
// values, nulls for what is not finite, and what is left out when not measured.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "monosl/io/circles_output.h"
#include "monosl/io/gapflush_output.h"
#include "monosl/io/slip_output.h"
#include "monosl/io/stripes_output.h"
#include "monosl/io/track_output.h"

namespace monosl::io {
namespace {

using nlohmann::json;

stripe::StripeResult TwoPieceStripes() {
  stripe::StripeResult r;
  r.status = stripe::StripeStatus::kAmbiguous;
  r.reason = "two assignments fit";
  r.laser_colour = LaserColour::kRed;
  r.direction = StripeDirection::kAcross;
  r.roi = cv::Rect(10, 20, 300, 200);
  r.background = 12.5;
  r.noise = 2;
  r.threshold = 30;
  r.saturated_fraction = 0.125;
  r.stripe_sigma_px = 1.5;
  r.milliseconds = 4;
  stripe::StripePiece a;
  a.points = {{{10, 50.25}, 100, 1.5f, false}, {{11, 50.5}, 90, 1.5f, false}};
  a.ends[0] = {9.5, 50.25};
  a.ends[1] = {11.5, 50.5};
  a.plane = 2;
  a.confidence = 1;
  a.chain = 0;
  a.candidate_planes = {1, 2};
  a.mean_intensity = 95;
  a.mean_width = 1.5;
  r.pieces.push_back(a);
  stripe::StripePiece b = a;
  b.plane = -1;
  b.confidence = 0.5;
  b.chain = 1;
  b.points.resize(1);
  b.saturated_fraction = 0.25;
  r.pieces.push_back(b);
  r.chains = {{{0}, 2, 0, 2, 95, 1.5, 0.1}, {{1}, -1, -1, 1, 95, 1.5, 0.1}};
  stripe::IdentityGroup g;
  g.chains = {0};
  g.basis = stripe::IdentityBasis::kWorkingRange;
  g.points = 2;
  g.description = "line 2 at 220 mm";
  g.alternatives = {{{2}, 2, 2, 220, true, NAN, false}};
  r.groups.push_back(g);
  return r;
}

TEST(JsonWriters, Stripes) {
  const json expected = json::parse(R"({
    "status": "ambiguous", "reason": "two assignments fit", "direction": "across", "roi": [10, 20, 300, 200],
    "background": 12.5, "noise": 2.0, "threshold": 30.0, "stripe_sigma_px": 1.5, "saturated_fraction": 0.125, "milliseconds": 4.0,
    "laser_colour": "red",
    "pieces": [
      {"plane": 2, "confidence": 1.0, "candidate_planes": [1, 2], "ends": [[9.5, 50.25], [11.5, 50.5]], "point_count": 2,
       "mean_intensity": 95.0, "mean_width_px": 1.5, "saturated_fraction": 0.0, "chain": 0, "points": [[10.0, 50.25], [11.0, 50.5]]},
      {"plane": null, "confidence": 0.5, "candidate_planes": [1, 2], "ends": [[9.5, 50.25], [11.5, 50.5]], "point_count": 1,
       "mean_intensity": 95.0, "mean_width_px": 1.5, "saturated_fraction": 0.25, "chain": 1, "points": [[10.0, 50.25]]}],
    "chains": [
      {"pieces": [0], "plane": 2, "group": 0, "length_px": 2.0, "mean_intensity": 95.0},
      {"pieces": [1], "plane": null, "group": null, "length_px": 1.0, "mean_intensity": 95.0}],
    "groups": [
      {"chains": [0], "decided_by": "working_range", "points": 2, "description": "line 2 at 220 mm",
       "alternatives": [{"planes": [2], "depth_mm": 220.0, "in_range": true, "bend_px": null, "ruled_out": false}]}]
  })");
  EXPECT_EQ(StripesToJson(TwoPieceStripes()), expected) << StripesToJson(TwoPieceStripes()).dump(1);
  json without_points = expected;
  for (json& piece : without_points["pieces"]) piece.erase("points");
  EXPECT_EQ(StripesToJson(TwoPieceStripes(), false), without_points);
}

TEST(JsonWriters, GapFlush) {
  gapflush::GapFlushResult r;
  r.status = gapflush::GapFlushStatus::kOk;
  r.gap_mm = 4.25;
  r.flush_mm = -0.5;
  r.gap_spread_mm = 0.01;
  r.flush_spread_mm = 0.02;
  r.verdict = gapflush::Verdict::kPass;
  r.distance_mm = 220;
  r.milliseconds = 12;
  r.stripe_result.milliseconds = 8;
  r.images_total = 2;
  r.images_used = 2;
  r.reference_surface.normal = {0, 0, -1};
  r.measured_surface.normal = {0, 0.6, -0.8};
  gapflush::StripeGapFlush used;
  used.plane = 1;
  used.gap_mm = 4.25;
  used.flush_mm = -0.5;
  used.used = true;
  used.reference_edge = {-2, 1, 220};
  used.measured_edge = {2.25, 1, 220.5};
  used.reference_edge_px = {100, 200};
  used.measured_edge_px = {140, 201};
  gapflush::StripeGapFlush refused;
  refused.plane = 3;
  refused.note = "saturated";
  r.stripes = {used, refused};
  const json expected = json::parse(R"({
    "status": "ok", "gap_mm": 4.25, "flush_mm": -0.5, "gap_spread_mm": 0.01, "flush_spread_mm": 0.02, "verdict": "pass",
    "distance_mm": 220.0, "milliseconds": 12.0, "stripe_milliseconds": 8.0, "images_total": 2, "images_used": 2,
    "joint_direction": [0.0, 1.0, 0.0], "joint_direction_assumed": false,
    "reference_normal": [0.0, 0.0, -1.0], "measured_normal": [0.0, 0.6, -0.8],
    "stripes": [
      {"plane": 1, "gap_mm": 4.25, "flush_mm": -0.5, "used": true, "reference_edge_mm": [-2.0, 1.0, 220.0],
       "measured_edge_mm": [2.25, 1.0, 220.5], "reference_edge_px": [100.0, 200.0], "measured_edge_px": [140.0, 201.0]},
      {"plane": 3, "gap_mm": null, "flush_mm": null, "used": false, "reference_edge_mm": [0.0, 0.0, 0.0],
       "measured_edge_mm": [0.0, 0.0, 0.0], "reference_edge_px": [0.0, 0.0], "measured_edge_px": [0.0, 0.0], "note": "saturated"}]
  })");
  EXPECT_EQ(GapFlushToJson(r), expected) << GapFlushToJson(r).dump(1);

  gapflush::GapFlushResult none;
  none.status = gapflush::GapFlushStatus::kNoJoint;
  none.reason = "the stripes do not break";
  const json unmeasured = GapFlushToJson(none);
  EXPECT_EQ(unmeasured["status"], "no_joint");
  EXPECT_EQ(unmeasured["reason"], "the stripes do not break");
  EXPECT_TRUE(unmeasured["gap_mm"].is_null() && unmeasured["flush_mm"].is_null() && unmeasured["distance_mm"].is_null());
  EXPECT_EQ(unmeasured["verdict"], "none");
}

TEST(JsonWriters, SlipReadingMeasuredAndNot) {
  slip::SlipReading r;
  r.frame = 5;
  r.measured = true;
  r.slip_mm = 0.812345;
  r.increment_mm = 0.4;
  r.rotation_deg = -0.123456;
  r.event = true;
  r.displacement_mm = 0.9;
  r.normal_mm = 0.05;
  r.edge_length_mm = 100.0004;
  slip::FacePose pose;
  pose.status = slip::SlipStatus::kOk;
  pose.face.normal = {0, 0.6, 0.8};
  pose.camera_from_object.translation() = Eigen::Vector3d(1.23456, -2, 500);
  const json expected = json::parse(R"({
    "frame": 5, "status": "ok", "slip_mm": 0.8123, "increment_mm": 0.4, "rotation_deg": -0.1235, "event": true,
    "displacement_mm": 0.9, "normal_mm": 0.05, "edge_length_mm": 100.0, "reference_mm": [1.2346, -2.0, 500.0],
    "face_normal": [0.0, 0.6, 0.8]
  })");
  EXPECT_EQ(SlipReadingToJson(r, pose), expected) << SlipReadingToJson(r, pose).dump();

  slip::SlipReading missed;
  missed.frame = 6;
  missed.status = slip::SlipStatus::kNoLaser;
  missed.reason = "no laser line";
  EXPECT_EQ(SlipReadingToJson(missed, {}), json::parse(R"({"frame": 6, "status": "no_laser", "reason": "no laser line"})"));
}

TEST(JsonWriters, TrackStateFoundAndLost) {
  track::TrackState s;
  s.frame = 12;
  s.mode = track::Mode::kTrack;
  s.found = true;
  s.centre = {123.4567, 67.8912};
  s.radius = 14.0241;
  s.pan_deg = 1.23456;
  s.tilt_deg = -0.4;
  s.axis_ratio = 0.61234;
  s.angle_deg = -33.3333;
  s.rho_colour = 0.93333;
  s.rho_shape = 0.88;
  EXPECT_EQ(TrackStateToJson(s), json::parse(R"({"frame": 12, "mode": "track", "found": true, "lost": false, "x": 123.457,
    "y": 67.891, "r": 14.024, "axis_ratio": 0.612, "angle_deg": -33.33, "pan_deg": 1.2346, "tilt_deg": -0.4, "rho_colour": 0.9333,
    "rho_shape": 0.88})"));
  track::TrackState lost;
  lost.frame = 13;
  lost.lost = true;
  lost.reason = "its colour is not the target's";
  EXPECT_EQ(TrackStateToJson(lost), json::parse(R"({"frame": 13, "mode": "detect", "found": false, "lost": true,
    "reason": "its colour is not the target's", "rho_colour": 0.0, "rho_shape": 0.0})"));
}

TEST(JsonWriters, Circles) {
  circles::Circle c;
  c.centre = {10.12345, 20.5};
  c.radius = 5.0004;
  c.score = 0.9876;
  c.axis_ratio = 0.99;
  c.complete = true;
  EXPECT_EQ(CirclesToJson({c}), json::parse(R"({"circles": [{"x": 10.123, "y": 20.5, "r": 5.0, "score": 0.988,
    "axis_ratio": 0.99, "complete": true}]})"));
  EXPECT_EQ(CirclesToJson({}), json::parse(R"({"circles": []})"));
}

}  // namespace
}  // namespace monosl::io
