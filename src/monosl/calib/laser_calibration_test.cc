#include "monosl/calib/laser_calibration.h"

#include <gtest/gtest.h>

#include "monosl/calib/intrinsics.h"
#include "monosl/calib/rectangle_target.h"
#include "monosl/core/error.h"
#include "monosl/core/geometry.h"
#include "monosl/core/sensor_design.h"
#include "monosl/core/units.h"
#include "monosl/gapflush/gauge.h"
#include "monosl/sim/builtin_scenes.h"
#include "monosl/sim/renderer.h"
#include "monosl/testing/test_sensors.h"
#include "monosl/surface/plane_estimate.h"
#include "monosl/surface/point_cloud.h"
#include "monosl/stripe/extractor.h"

namespace monosl::calib {
namespace {

using namespace monosl::testing;

sim::RenderOptions Options() {
  sim::RenderOptions o;
  o.laser.sheet_sigma_mm = 0.15;
  o.camera.supersampling = 3;
  return o;
}

// A built-in calibration scene's views, each with the laser on and off.
struct Views {
  sim::SimulationCase simulation;
  std::vector<cv::Mat> images, off;
  std::vector<std::string> names;
};

Views RenderViews(const Sensor& sensor, const std::string& scene, const std::map<std::string, std::string>& parameters) {
  Views v;
  v.simulation = sim::BuildBuiltinScene(scene, sensor, parameters);
  for (size_t k = 0; k < v.simulation.views.size(); ++k) {
    const sim::RenderedFrame f = sim::Renderer(sensor, v.simulation.views[k].scene, Options()).Render(k + 1, true);
    v.images.push_back(f.image);
    v.off.push_back(f.laser_off);
    v.names.push_back(v.simulation.views[k].name);
  }
  return v;
}

// The thesis's rectangle views as laser-on/off pairs.
struct Pairs {
  sim::SimulationCase simulation;
  std::vector<std::pair<cv::Mat, cv::Mat>> images;
  std::vector<std::string> names;
};

Pairs RenderPairs(const Sensor& sensor, const std::map<std::string, std::string>& parameters) {
  Views v = RenderViews(sensor, "calib_rectangle", parameters);
  Pairs p{std::move(v.simulation), {}, std::move(v.names)};
  for (size_t k = 0; k < v.images.size(); ++k) p.images.push_back({v.images[k], v.off[k]});
  return p;
}

double AngleDeg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return AngleBetweenAxes(a, b) * kDegPerRad;
}

// Edge fitting finds the vertices ten times closer than corner refinement (the thesis's Harris corners).
TEST(RectangleTarget, EdgeFittedVerticesBeatCornerRefinement) {
  const Sensor sensor = BuiltinSensor("thesis");
  const sim::SimulationCase s = sim::BuildBuiltinScene("calib_rectangle", sensor, {{"poses", "2"}, {"tilt", "40"}});
  for (size_t v = 0; v < s.views.size(); ++v) {
    const cv::Mat off = sim::Renderer(sensor, s.views[v].scene, Options()).Render(v + 1, true).laser_off;
    double worst[2] = {0, 0};
    int m = 0;
    for (VertexMethod method : {VertexMethod::kEdges, VertexMethod::kHarris}) {
      const RectangleDetection d = DetectRectangle(off, sensor.camera(), method);
      ASSERT_TRUE(d.found) << d.reason;
      // The detection's vertex order starts anywhere: the best cyclic match.
      double best = 1e9;
      for (int shift = 0; shift < 4; ++shift) {
        double e = 0;
        for (int k = 0; k < 4; ++k) {
          const auto& t = s.views[v].truth["vertices_px"][(k + shift) % 4];
          e = std::max(e, (d.vertices[k] - Eigen::Vector2d(t[0], t[1])).norm());
        }
        best = std::min(best, e);
      }
      worst[m++] = best;
    }
    EXPECT_LT(worst[0], 0.08) << "edges";
    EXPECT_GT(worst[1], 2.0 * worst[0]) << "corner refinement";
    // The pose from the edges puts the target plane where it is.
    const RectanglePose pose = EstimateRectanglePose(DetectRectangle(off, sensor.camera()), sensor.camera(), 30, 20);
    Eigen::Isometry3d truth;
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) truth.matrix()(r, c) = s.views[v].truth["camera_from_target"][r][c];
    EXPECT_LT(AngleDeg(pose.plane.normal, truth.linear().col(2)), 0.01);
    EXPECT_LT(std::abs(pose.plane.SignedDistance(truth * Eigen::Vector3d(15, 10, 0))), 0.01);
  }
}

TEST(LaserCalibration, RecoversTheFanFromRectanglePairs) {
  const Sensor sensor = testing::SmallTestSensor();
  const Pairs pairs = RenderPairs(sensor, {{"poses", "6"}, {"tilt", "40"}});
  LaserCalibrationOptions options;
  options.working_range = WorkingRange{172, 268};
  const LaserCalibrationResult r = CalibrateLaserWithRectangle(sensor.camera(), pairs.images, pairs.names, 30, 20, options);
  ASSERT_EQ(r.sensor.plane_count(), 5);
  for (int i = 0; i < 5; ++i) {
    EXPECT_LT(AngleDeg(r.sensor.laser_planes()[i].normal, sensor.laser_planes()[i].normal), 0.02) << "plane " << i;
    const Eigen::Vector3d p = sensor.camera_from_laser() * Eigen::Vector3d(0, 220 * std::tan(sensor.plane_angles_rad()[i]), 220);
    EXPECT_LT(std::abs(r.sensor.laser_planes()[i].SignedDistance(p)), 0.02) << "plane " << i;
    EXPECT_GT(r.planes[i].points, 1000);
  }
  const Eigen::AngleAxisd rotation(r.sensor.camera_from_laser().linear().transpose() * sensor.camera_from_laser().linear());
  EXPECT_LT(rotation.angle() * kDegPerRad, 0.05);
  EXPECT_LT((r.sensor.camera_from_laser().translation() - sensor.camera_from_laser().translation()).norm(), 0.3);
}

TEST(LaserCalibration, FailuresSayWhatIsWrong) {
  const Sensor sensor = testing::SmallTestSensor();
  Pairs pairs = RenderPairs(sensor, {{"poses", "4"}, {"tilt", "40"}});
  auto message = [&](const std::vector<std::pair<cv::Mat, cv::Mat>>& images) {
    try {
      CalibrateLaserWithRectangle(sensor.camera(), images, pairs.names, 30, 20, {});
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("(calibrated)");
  };
  // Two poses are not enough.
  EXPECT_NE(message({pairs.images[0], pairs.images[1]}).find("2 usable poses, at least 3 needed"), std::string::npos);
  // The target moved between the laser-on and the laser-off image: that pose is left out, and says why.
  auto moved = pairs.images;
  moved[0].second = pairs.images[1].second;
  const LaserCalibrationResult without_one = CalibrateLaserWithRectangle(sensor.camera(), moved, pairs.names, 30, 20, {});
  EXPECT_FALSE(without_one.views[0].used);
  EXPECT_NE(without_one.views[0].reason.find("the target moved between the laser-on and the laser-off image"), std::string::npos);
  moved[1].second = pairs.images[2].second;
  EXPECT_NE(message(moved).find("pose_01: the target moved"), std::string::npos) << message(moved);
  // No laser on the target.
  auto dark = pairs.images;
  for (auto& p : dark) p.first = p.second;
  EXPECT_NE(message(dark).find("no laser line found on the target"), std::string::npos) << message(dark);
  // Poses that are hardly tilted to each other.
  const Pairs flat = RenderPairs(sensor, {{"poses", "4"}, {"tilt", "2"}});
  try {
    CalibrateLaserWithRectangle(sensor.camera(), flat.images, flat.names, 30, 20, {});
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("tilt the target at least"), std::string::npos) << e.what();
  }
  // The rectangle partly out of view: the target moved far to one side.
  sim::SimulationCase aside = sim::BuildBuiltinScene("calib_rectangle", sensor, {{"poses", "1"}, {"tilt", "10"}});
  for (sim::Primitive& primitive : aside.views[0].scene.primitives) {
    primitive.world_from_local = Eigen::Translation3d(-35.0, 0.0, 0.0) * primitive.world_from_local;
  }
  const cv::Mat cut = sim::Renderer(sensor, aside.views[0].scene, Options()).Render(1, true).laser_off;
  EXPECT_NE(DetectRectangle(cut, sensor.camera()).reason.find("not fully visible"), std::string::npos)
      << DetectRectangle(cut, sensor.camera()).reason;
}

// A single-line laser whose stripe runs down the image, calibrated on the
// chessboard used for the intrinsics, the stripe on the board.
TEST(LaserCalibration, ChessboardVariantWithASingleVerticalLine) {
  SensorDesign design;
  design.image_width = 648;
  design.image_height = 486;
  design.pixel_pitch_um = 8.8;
  design.line_count = 1;
  design.direction = StripeDirection::kDown;
  design.baseline_mm = 40;
  const Sensor sensor = DesignSensor(design);
  const Views boards =
      RenderViews(sensor, "calib_chessboard", {{"poses", "8"}, {"square", "4"}, {"board", "7x5"}, {"tilt", "45"}, {"laser", "on"}});
  LaserCalibrationOptions options;
  options.min_poses = 3;
  const Eigen::Vector3d p = sensor.camera_from_laser() * Eigen::Vector3d(0, 0, 220);
  // With laser-off images, and without (the stripe then runs beside the squares' edges).
  for (bool with_off : {true, false}) {
    SCOPED_TRACE(with_off ? "with laser-off images" : "without laser-off images");
    const LaserCalibrationResult r =
        CalibrateLaserWithTarget(sensor.camera(), boards.images, with_off ? boards.off : std::vector<cv::Mat>{}, boards.names,
                                 CalibrationTarget::Chessboard({7, 5}, 4.0), options);
    ASSERT_EQ(r.sensor.plane_count(), 1);
    EXPECT_EQ(r.sensor.stripe_direction(), StripeDirection::kDown);
    EXPECT_LT(AngleDeg(r.sensor.laser_planes()[0].normal, sensor.laser_planes()[0].normal), 0.05);
    EXPECT_LT(std::abs(r.sensor.laser_planes()[0].SignedDistance(p)), 0.05);
  }
}

// A plate of dark circles with three laser lines across it, with and without
// laser-off images: the planes as from a chessboard.
TEST(LaserCalibration, CircleGridVariant) {
  SensorDesign design;
  design.image_width = 648;
  design.image_height = 486;
  design.pixel_pitch_um = 8.8;
  design.line_count = 3;
  design.baseline_mm = 40;
  design.line_spacing_deg = 2.0;  // all three lines on the plate
  const Sensor sensor = DesignSensor(design);
  const Views plates = RenderViews(sensor, "calib_chessboard",
                                   {{"poses", "8"}, {"square", "5"}, {"board", "7x5"}, {"tilt", "45"}, {"laser", "on"}, {"pattern", "circles"}});
  LaserCalibrationOptions options;
  options.min_poses = 3;
  for (bool with_off : {true, false}) {
    SCOPED_TRACE(with_off ? "with laser-off images" : "without laser-off images");
    const LaserCalibrationResult r =
        CalibrateLaserWithTarget(sensor.camera(), plates.images, with_off ? plates.off : std::vector<cv::Mat>{}, plates.names,
                                 CalibrationTarget::Circles({7, 5}, 5.0), options);
    ASSERT_EQ(r.sensor.plane_count(), 3);
    for (int i = 0; i < 3; ++i) {
      EXPECT_LT(AngleDeg(r.sensor.laser_planes()[i].normal, sensor.laser_planes()[i].normal), 0.05) << "plane " << i;
      const Eigen::Vector3d p = sensor.camera_from_laser() * Eigen::Vector3d(0, 220 * std::tan(sensor.plane_angles_rad()[i]), 220);
      EXPECT_LT(std::abs(r.sensor.laser_planes()[i].SignedDistance(p)), 0.05) << "plane " << i;
    }
  }
}

// End to end: a camera calibrated from simulated chessboards and a laser
// calibrated from simulated rectangle pairs measure a gap & flush specimen
// and a plane as the true sensor does. On this quarter-resolution sensor the
// focal length comes out of the chessboards 0.01–0.16 % off, depending on
// the images' noise, and the absolute range of a plane scales with it; the
// laser calibration must add nothing to that (0.004–0.02 % seen over twelve
// noise seeds). The full-resolution check is in bench/bench_calibration.
TEST(LaserCalibration, EndToEndCalibrationMeasuresAsTheTrueSensor) {
  const Sensor truth = testing::SmallTestSensor();
  const sim::SimulationCase boards = sim::BuildBuiltinScene("calib_chessboard", truth, {{"poses", "16"}, {"square", "4"}, {"board", "7x5"}, {"tilt", "50"}});
  std::vector<cv::Mat> board_images;
  std::vector<std::string> board_names;
  sim::RenderOptions dark = Options();
  dark.laser.on = false;
  for (size_t k = 0; k < boards.views.size(); ++k) {
    board_images.push_back(sim::Renderer(truth, boards.views[k].scene, dark).Render(k + 1).image);
    board_names.push_back(boards.views[k].name);
  }
  IntrinsicsOptions intrinsics;
  intrinsics.target = CalibrationTarget::Chessboard({7, 5}, 4.0);
  intrinsics.fix_k3 = FixK3::kYes;
  const IntrinsicsResult camera = CalibrateIntrinsics(board_images, board_names, intrinsics);
  const Pairs pairs = RenderPairs(truth, {{"poses", "8"}, {"tilt", "40"}});
  LaserCalibrationOptions options;
  options.working_range = WorkingRange{172, 268};
  const Sensor calibrated = CalibrateLaserWithRectangle(camera.camera, pairs.images, pairs.names, 30, 20, options).sensor;

  const sim::SimulationCase specimen = sim::BuildBuiltinScene("gapflush", truth, {{"gap", "4"}, {"flush", "0.6"}});
  const cv::Mat image = sim::Renderer(truth, specimen.views[0].scene, Options()).Render(9).image;
  const gapflush::GapFlushResult with_truth = gapflush::GapFlushGauge(truth, {}).Measure(image);
  const gapflush::GapFlushResult with_calibration = gapflush::GapFlushGauge(calibrated, {}).Measure(image);
  ASSERT_EQ(with_calibration.status, gapflush::GapFlushStatus::kOk) << with_calibration.reason;
  EXPECT_NEAR(with_calibration.gap_mm, with_truth.gap_mm, 0.005);
  EXPECT_NEAR(with_calibration.flush_mm, with_truth.flush_mm, 0.005);

  const sim::SimulationCase plane = sim::BuildBuiltinScene("plane", truth, {{"angle", "25"}});
  const cv::Mat plane_image = sim::Renderer(truth, plane.views[0].scene, Options()).Render(10).image;
  const auto estimate = [&](const Sensor& s) {
    return surface::EstimatePlane(surface::StripeCloud(s, stripe::StripeExtractor({}, &s).Extract(plane_image)));
  };
  const surface::PlaneEstimate a = estimate(truth), b = estimate(calibrated);
  EXPECT_NEAR(b.angle_deg, a.angle_deg, 0.02);
  const double focal_error = camera.camera.fx() / truth.camera().fx() - 1;
  EXPECT_NEAR(b.range_mm / a.range_mm - 1, focal_error, 4e-4) << "range " << b.range_mm << " mm for " << a.range_mm << " mm";
}

}  // namespace
}  // namespace monosl::calib
