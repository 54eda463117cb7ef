#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "monosl/core/error.h"
#include "monosl/core/geometry.h"
#include "monosl/core/sensor_design.h"
#include "monosl/core/units.h"
#include "monosl/sim/builtin_scenes.h"
#include "monosl/sim/renderer.h"
#include "monosl/slip/face_pose.h"
#include "monosl/slip/features.h"
#include "monosl/slip/slip_tracker.h"

namespace monosl::slip {
namespace {

// The built-in slip sensor's optics with a quarter of its pixels (0.23 mm
// per pixel at 500 mm), so the tolerances here are a few times looser than
// the full-size figures in bench/bench_slip.
Sensor SmallSlipSensor() {
  SensorDesign design = BuiltinDesign("slip");
  design.image_width = 640;
  design.image_height = 480;
  design.pixel_pitch_um *= 2.0;
  return DesignSensor(design);
}

sim::RenderOptions Rendering() {
  sim::RenderOptions o;
  o.camera.supersampling = 3;
  o.camera.jitter = true;
  o.camera.speckle_contrast = 0.2;
  return o;
}

Eigen::Isometry3d TruthPose(const nlohmann::json& truth) {
  Eigen::Matrix4d m;
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) m(r, c) = truth["camera_from_object"][r][c].get<double>();
  }
  return Eigen::Isometry3d(m);
}

std::map<std::string, std::string> Frames(int n, const std::string& events, const std::string& slips, const std::string& turns) {
  return {{"frames", std::to_string(n)}, {"event_frames", events}, {"slips", slips}, {"rotations", turns}};
}

struct Sequence {
  sim::SimulationCase simulation;
  std::vector<cv::Mat> images;
};

Sequence Render(const Sensor& sensor, std::map<std::string, std::string> parameters, const sim::RenderOptions& options = Rendering()) {
  Sequence s;
  if (!parameters.count("frames")) parameters.merge(Frames(1 + 1, "1", "0.5", "0"));
  s.simulation = sim::BuildBuiltinScene("slip_sequence", sensor, parameters);
  for (size_t k = 0; k < s.simulation.views.size(); ++k) {
    s.images.push_back(sim::Renderer(sensor, s.simulation.views[k].scene, options).Render(40 + k).image);
  }
  return s;
}

void ExpectPoseMatchesTruth(const FacePose& pose, const nlohmann::json& truth, double label_width) {
  ASSERT_TRUE(pose.ok()) << pose.reason;
  const Eigen::Isometry3d expected = TruthPose(truth);
  const Eigen::Vector3d error = expected.inverse() * pose.reference();  // in the object frame
  EXPECT_LT(error.head<2>().norm(), 0.1) << error.transpose();          // along the face
  EXPECT_LT(std::abs(error.z()), 0.6);                                   // depth: triangulation at 0.23 mm/px
  const double normal_deg = AngleBetween(pose.face.normal, expected.linear().col(2)) * kDegPerRad;
  EXPECT_LT(normal_deg, 0.3);
  EXPECT_GT(pose.camera_from_object.linear().col(0).dot(expected.linear().col(0)), std::cos(0.3 * kRadPerDeg));
  EXPECT_NEAR(pose.edge_length_mm, label_width, 0.3);
  EXPECT_LT(pose.skew_deg, 1.0);
}

TEST(SlipPose, ARejectionLimitOfZeroIsRefusedByName) {
  PoseOptions options;
  EXPECT_NO_THROW(options.Check());
  options.max_rms_px = 0;
  try {
    options.Check();
    FAIL() << "max_rms_px 0 accepted";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "slip pose options: max_rms_px must be in (0, 100] px, got 0");
  }
}

TEST(SlipPose, MatchesTruthWithTheHiddenEdgeEitherSide) {
  const Sensor sensor = SmallSlipSensor();
  for (const std::string hidden : {"bottom", "top"}) {
    SCOPED_TRACE("hidden " + hidden);
    const Sequence s = Render(sensor, {{"hidden", hidden}, {"label_width", "90"}, {"tilt_x", "12"}});
    const SlipFeatures features = DetectSlipFeatures(s.images[0], sensor);
    ASSERT_TRUE(features.found()) << features.reason;
    EXPECT_FALSE(features.whole_rectangle);
    ExpectPoseMatchesTruth(EstimateFacePose(features, sensor), s.simulation.views[0].truth, 90.0);
  }
}

// The label's end edge slants out of the view: one of its corners lies
// beyond the image border, where the end edge and that side meet.
TEST(SlipPose, EndEdgeRunningOutOfView) {
  const Sensor sensor = SmallSlipSensor();
  const Sequence s = Render(sensor, {{"distance", "544"}, {"tilt_x", "4.8"}, {"tilt_y", "6.9"}, {"spin", "2.6"},
                                     {"label_width", "186"}, {"visible", "0.94"}, {"hidden", "top"}});
  const SlipFeatures features = DetectSlipFeatures(s.images[0], sensor);
  ASSERT_TRUE(features.found()) << features.reason;
  auto in_view = [&](const Eigen::Vector2d& p) { return p.x() >= 0 && p.y() >= 0 && p.x() < s.images[0].cols && p.y() < s.images[0].rows; };
  EXPECT_NE(in_view(features.corners[0]), in_view(features.corners[1])) << features.corners[0].transpose() << " | "
                                                                        << features.corners[1].transpose();
  ExpectPoseMatchesTruth(EstimateFacePose(features, sensor), s.simulation.views[0].truth, 186.0);
}

TEST(SlipPose, SizeEstimateAcrossDistancesAndLabelWidths) {
  const Sensor sensor = SmallSlipSensor();
  for (const auto& [distance, width] : std::vector<std::pair<std::string, double>>{{"350", 60.0}, {"800", 140.0}}) {
    SCOPED_TRACE("distance " + distance);
    const Sequence s = Render(sensor, {{"distance", distance}, {"label_width", std::to_string(width)}, {"tilt_y", "18"}});
    const FacePose pose = EstimateFacePose(DetectSlipFeatures(s.images[0], sensor), sensor);
    ASSERT_TRUE(pose.ok()) << pose.reason;
    // The depth error of triangulation scales with distance²; the edge length with it.
    EXPECT_NEAR(pose.edge_length_mm, width, distance == "350" ? 0.15 : 0.5);
  }
}

TEST(SlipPose, RefinementImposesTheRightAngle) {
  const Sensor sensor = SmallSlipSensor();
  const Sequence s = Render(sensor, {{"tilt_x", "25"}, {"tilt_y", "-20"}, {"distance", "600"}});
  const SlipFeatures features = DetectSlipFeatures(s.images[0], sensor);
  PoseOptions direct;
  direct.refine = false;
  const FacePose unrefined = EstimateFacePose(features, sensor, direct);
  const FacePose refined = EstimateFacePose(features, sensor);
  ASSERT_TRUE(unrefined.ok() && refined.ok());
  const Eigen::Matrix3d r = refined.camera_from_object.linear();
  EXPECT_NEAR(r.col(0).dot(r.col(1)), 0.0, 1e-9);
  EXPECT_LE(refined.rms_px, unrefined.rms_px + 1e-6);
  ExpectPoseMatchesTruth(refined, s.simulation.views[0].truth, 100.0);
}

TEST(SlipPose, WholeRectangleInViewUsesTheEndNearerTheLaser) {
  const Sensor sensor = SmallSlipSensor();
  const Sequence s = Render(sensor, {{"label_length", "100"}, {"visible", "0.3"}});
  const SlipFeatures features = DetectSlipFeatures(s.images[0], sensor);
  ASSERT_TRUE(features.found()) << features.reason;
  EXPECT_TRUE(features.whole_rectangle);
  ExpectPoseMatchesTruth(EstimateFacePose(features, sensor), s.simulation.views[0].truth, 100.0);
}

TEST(SlipSequence, SlipsTurnsAndEventsFollowTheTruth) {
  const Sensor sensor = SmallSlipSensor();
  // 0.2 mm with a 1° turn (below the threshold), then 1.0 mm (an event), then 0.3 mm.
  const Sequence s = Render(sensor, Frames(8, "2,5,6", "0.2,1.0,0.3", "1,0,0"));
  SlipTracker tracker(0.5);
  for (size_t k = 0; k < s.images.size(); ++k) {
    SCOPED_TRACE("frame " + std::to_string(k));
    const SlipReading reading = tracker.Update(EstimateFacePose(DetectSlipFeatures(s.images[k], sensor), sensor));
    const nlohmann::json& truth = s.simulation.truth["frames"][k];
    ASSERT_TRUE(reading.measured) << reading.reason;
    EXPECT_EQ(reading.frame, static_cast<int>(k));
    EXPECT_NEAR(reading.slip_mm, truth["slip_mm"].get<double>(), 0.08);
    EXPECT_NEAR(reading.increment_mm, truth["increment_mm"].get<double>(), 0.1);
    EXPECT_NEAR(reading.rotation_deg, truth["rotation_deg"].get<double>(), 0.2);
    EXPECT_EQ(reading.event, truth["event"].get<bool>());
    EXPECT_EQ(reading.event, k == 5);
  }
}

// Under a strong tilt the label is a trapezoid; its hidden edge may be
// beyond any border; a grainy face and a faint label. Each frame's slip must
// follow the truth and the event be found.
TEST(SlipSequence, TiltedGrainyFaceWithTheHiddenEdgeAtTheTopOrTheSide) {
  struct Case {
    std::string hidden;
    StripeDirection direction;
  };
  for (const Case& c : {Case{"top", StripeDirection::kAcross}, Case{"right", StripeDirection::kDown}}) {
    SCOPED_TRACE("hidden " + c.hidden);
    SensorDesign design = BuiltinDesign("slip");
    design.image_width = 640;
    design.image_height = 480;
    design.pixel_pitch_um *= 2.0;
    design.direction = c.direction;
    const Sensor sensor = DesignSensor(design);
    std::map<std::string, std::string> p = Frames(4, "2", "0.8", "0");
    p.merge(std::map<std::string, std::string>{{"hidden", c.hidden}, {"tilt_x", "22"}, {"tilt_y", "-26"}, {"spin", "6"},
                                               {"label_width", "110"}, {"visible", "0.6"}, {"albedo", "0.7"},
                                               {"label_albedo", "0.52"}, {"texture", "0.1"}, {"distance", "520"}});
    const Sequence s = Render(sensor, p);
    SlipTracker tracker(0.5);
    for (size_t k = 0; k < s.images.size(); ++k) {
      SCOPED_TRACE("frame " + std::to_string(k));
      const SlipReading reading = tracker.Update(EstimateFacePose(DetectSlipFeatures(s.images[k], sensor), sensor));
      ASSERT_TRUE(reading.measured) << reading.reason;
      EXPECT_NEAR(reading.slip_mm, s.simulation.truth["frames"][k]["slip_mm"].get<double>(), 0.05);
      EXPECT_EQ(reading.event, k == 2);
    }
  }
}

TEST(SlipFeatures, FramesWithoutRectangleOrLaserGetAStatus) {
  const Sensor sensor = SmallSlipSensor();
  {
    const Sequence plain = Render(sensor, {{"label_albedo", "0.75"}});
    const SlipFeatures features = DetectSlipFeatures(plain.images[0], sensor);
    EXPECT_FALSE(features.found());
    EXPECT_EQ(features.status, SlipStatus::kNoRectangle);
    EXPECT_FALSE(features.reason.empty());
  }
  {
    sim::RenderOptions dark = Rendering();
    dark.laser.power = 0.0;
    const Sequence off = Render(sensor, {}, dark);
    const SlipFeatures features = DetectSlipFeatures(off.images[0], sensor);
    EXPECT_EQ(features.status, SlipStatus::kNoLaser);
    const FacePose pose = EstimateFacePose(features, sensor);
    EXPECT_FALSE(pose.ok());
    EXPECT_EQ(pose.status, SlipStatus::kNoLaser);
  }
  {
    // A short label that ends before the laser line reaches it.
    const Sequence short_label = Render(sensor, {{"label_length", "20"}, {"visible", "0.7"}});
    const SlipFeatures features = DetectSlipFeatures(short_label.images[0], sensor);
    EXPECT_FALSE(features.found());
    EXPECT_EQ(features.status, SlipStatus::kLaserMissesRectangle) << features.reason;
  }
  {
    // The end edge smeared out (defocus, a smudge): the reason names it.
    const Sequence s = Render(sensor, {{"tilt_x", "15"}});
    ASSERT_EQ(s.images[0].type(), CV_8UC1);
    const SlipFeatures sharp = DetectSlipFeatures(s.images[0], sensor);
    ASSERT_TRUE(sharp.found()) << sharp.reason;
    cv::Mat blurred;
    cv::GaussianBlur(s.images[0], blurred, cv::Size(0, 0), 12.0);
    cv::Mat smeared = s.images[0].clone();
    for (int y = 0; y < smeared.rows; ++y) {
      for (int x = 0; x < smeared.cols; ++x) {
        if (std::abs(sharp.end_edge.homogeneous.dot(Eigen::Vector3d(x, y, 1))) < 25.0) smeared.at<uint8_t>(y, x) = blurred.at<uint8_t>(y, x);
      }
    }
    const SlipFeatures features = DetectSlipFeatures(smeared, sensor);
    EXPECT_FALSE(features.found());
    EXPECT_EQ(features.status, SlipStatus::kNoRectangle);
    EXPECT_NE(features.reason.find("end edge"), std::string::npos) << features.reason;
  }
}

TEST(SlipFeatures, RejectsImagesThatDoNotFitTheSensor) {
  const Sensor sensor = SmallSlipSensor();
  EXPECT_THROW(DetectSlipFeatures(cv::Mat(), sensor), Error);
  EXPECT_THROW(DetectSlipFeatures(cv::Mat::zeros(100, 100, CV_8U), sensor), Error);
  EXPECT_THROW(DetectSlipFeatures(cv::Mat::zeros(480, 640, CV_32F), sensor), Error);
  try {
    DetectSlipFeatures(cv::Mat::zeros(100, 100, CV_8U), sensor);
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("640"), std::string::npos) << e.what();
  }
}

FacePose SyntheticPose(const Eigen::Vector3d& reference, double turn_deg) {
  FacePose pose;
  pose.status = SlipStatus::kOk;
  pose.camera_from_object.linear() = Eigen::AngleAxisd(turn_deg * kRadPerDeg, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  pose.camera_from_object.translation() = reference;
  pose.edge_length_mm = 50.0;
  return pose;
}

TEST(SlipTracker, SeparatesMotionAlongTheFaceFromMotionAlongItsNormal) {
  SlipTracker tracker(0.5);
  tracker.Update(SyntheticPose({0, 0, 500}, 0));
  // 0.3 mm along the face, 0.4 mm away from the camera, a 2° turn. The slip
  // is read where the point's ray meets the first face (z = 500).
  const double on_face = 500.0 / 500.4;
  const SlipReading a = tracker.Update(SyntheticPose({0.3, 0, 500.4}, 2.0));
  EXPECT_NEAR(a.slip_mm, 0.3 * on_face, 1e-12);
  EXPECT_NEAR(a.normal_mm, 0.4, 1e-12);
  EXPECT_NEAR(a.displacement_mm, 0.5, 1e-12);
  EXPECT_NEAR(a.rotation_deg, 2.0, 1e-9);
  EXPECT_FALSE(a.event);
  // A frame without a pose: no numbers, and the next increment spans it.
  FacePose lost;
  lost.status = SlipStatus::kNoRectangle;
  const SlipReading gap = tracker.Update(lost);
  EXPECT_FALSE(gap.measured);
  EXPECT_EQ(gap.status, SlipStatus::kNoRectangle);
  const SlipReading b = tracker.Update(SyntheticPose({0.9, 0.0, 500.4}, -1.0));
  EXPECT_EQ(b.frame, 3);
  EXPECT_NEAR(b.increment_mm, 0.6 * on_face, 1e-12);
  EXPECT_TRUE(b.event);
  EXPECT_NEAR(b.rotation_deg, -1.0, 1e-9);
  tracker.Reset();
  EXPECT_NEAR(tracker.Update(SyntheticPose({5, 5, 600}, 0)).slip_mm, 0.0, 1e-12);
  // A point misplaced along its own viewing ray (a depth error) has not slipped.
  const SlipReading deeper = tracker.Update(SyntheticPose(Eigen::Vector3d(5, 5, 600) * 1.002, 0));
  EXPECT_NEAR(deeper.slip_mm, 0.0, 1e-9);
  EXPECT_NEAR(deeper.displacement_mm, 0.002 * Eigen::Vector3d(5, 5, 600).norm(), 1e-9);
  EXPECT_THROW(SlipTracker(0.0), Error);
  EXPECT_THROW(SlipTracker(-1.0), Error);
}

}  // namespace
}  // namespace monosl::slip
