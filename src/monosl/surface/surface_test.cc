#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <set>

#include "monosl/core/error.h"
#include "monosl/core/sensor_design.h"
#include "monosl/core/units.h"
#include "monosl/sim/builtin_scenes.h"
#include "monosl/sim/renderer.h"
#include "monosl/testing/test_sensors.h"
#include "monosl/stripe/extractor.h"
#include "monosl/surface/height_grid.h"
#include "monosl/surface/landing.h"
#include "monosl/surface/plane_estimate.h"
#include "monosl/surface/point_cloud.h"
#include "monosl/surface/poses.h"
#include "monosl/surface/surface_measurement.h"

namespace monosl::surface {
namespace {

using namespace monosl::testing;

sim::RenderOptions Options() {
  sim::RenderOptions o;
  o.laser.sheet_sigma_mm = 0.15;
  o.camera.speckle_contrast = 0.2;
  return o;
}

// Renders every view of a scene and fuses the clouds with the true poses.
std::vector<CloudPoint> ScanCloud(const Sensor& sensor, const sim::SimulationCase& simulation, uint64_t seed = 1) {
  std::vector<CloudPoint> cloud;
  const stripe::StripeExtractor extractor({}, &sensor);
  for (size_t k = 0; k < simulation.views.size(); ++k) {
    const sim::SimView& view = simulation.views[k];
    const cv::Mat image = sim::Renderer(sensor, view.scene, Options()).Render(seed + k).image;
    Eigen::Isometry3d world_from_laser = Eigen::Isometry3d::Identity();
    if (view.truth.contains("world_from_laser")) {
      for (int r = 0; r < 4; ++r)
        for (int c = 0; c < 4; ++c) world_from_laser.matrix()(r, c) = view.truth["world_from_laser"][r][c];
    }
    AddToCloud(StripeCloud(sensor, extractor.Extract(image), static_cast<int>(k)), world_from_laser, &cloud);
  }
  return cloud;
}

TEST(PlaneEstimate, AngleAndDistanceOfTiltedPlanes) {
  const Sensor sensor = testing::SmallTestSensor();
  for (const std::string axis : {"0", "90", "45"}) {
    for (const std::string angle : {"0.5", "30.55", "50"}) {
      SCOPED_TRACE("angle " + angle + " about an axis at " + axis + "°");
      const sim::SimulationCase plane = sim::BuildBuiltinScene("plane", sensor, {{"angle", angle}, {"axis", axis}});
      const PlaneEstimate estimate = EstimatePlane(ScanCloud(sensor, plane));
      ASSERT_EQ(estimate.status, PlaneStatus::kOk) << estimate.reason;
      EXPECT_NEAR(estimate.angle_deg, plane.truth["angle_deg"].get<double>(), 0.1);
      EXPECT_NEAR(estimate.distance_mm, plane.truth["distance_mm"].get<double>(), 0.1);
      EXPECT_NEAR(estimate.range_mm, plane.truth["range_mm"].get<double>(), 0.1);
      const Eigen::Vector3d truth(plane.truth["normal"][0], plane.truth["normal"][1], plane.truth["normal"][2]);
      EXPECT_GT(estimate.plane.normal.dot(truth), std::cos(0.1 * kRadPerDeg)) << "normal towards the sensor";
      EXPECT_LT(estimate.rms_mm, 0.2);  // the small sensor: 1.4 mm of depth per pixel
    }
  }
}

TEST(PlaneEstimate, AngleFromAnotherReferenceAxis) {
  const Sensor sensor = testing::SmallTestSensor();
  const sim::SimulationCase plane = sim::BuildBuiltinScene("plane", sensor, {{"angle", "20"}, {"axis", "0"}});
  PlaneEstimateOptions options;
  // The plane's own normal as the reference (gravity from an IMU, say): 0°.
  options.reference_axis = Eigen::Vector3d(plane.truth["normal"][0], plane.truth["normal"][1], plane.truth["normal"][2]);
  const PlaneEstimate estimate = EstimatePlane(ScanCloud(sensor, plane), options);
  EXPECT_NEAR(estimate.angle_deg, 0.0, 0.1);
  options.reference_axis = Eigen::Vector3d(0, 0, 0);
  EXPECT_THROW(EstimatePlane(ScanCloud(sensor, plane), options), Error);
}

TEST(PlaneEstimate, StatusesInsteadOfGuesses) {
  EXPECT_EQ(EstimatePlane({}).status, PlaneStatus::kNoStripes);
  std::vector<CloudPoint> line;
  for (int i = 0; i < 100; ++i) line.push_back({Eigen::Vector3d(i, 0, 220), 2, 1.0f, 0});
  EXPECT_EQ(EstimatePlane(line).status, PlaneStatus::kOneStripe);
  line.resize(10);
  EXPECT_EQ(EstimatePlane(line).status, PlaneStatus::kTooFewPoints);
}

// A three-line sensor with a wide baseline, 648×486, 172–268 mm.
Sensor ThreeLineSensor() {
  SensorDesign design;
  design.image_width = 648;
  design.image_height = 486;
  design.pixel_pitch_um = 2.2 * 2590.0 / 648.0;
  design.line_count = 3;
  return DesignSensor(design);
}

// Planes steep to laser Z (39°) seen by three lines: an answer that is ok
// is right. And a stripe triangulated with the wrong laser plane (its plane
// turned 0.5° about the laser's X axis, a line given another line's
// plane in miniature) leaves the stripes off one plane: not ok, and said why.
TEST(SurfaceMeasurement, SteepPlaneSeenByThreeLinesIsRightOrNotOk) {
  const Sensor sensor = ThreeLineSensor();
  int ok = 0;
  cv::Mat middle;
  for (const std::string distance : {"185", "220", "255"}) {
    for (const std::string axis : {"0", "90"}) {
      SCOPED_TRACE("distance " + distance + " mm, tilt axis at " + axis + "°");
      const sim::SimulationCase plane = sim::BuildBuiltinScene("plane", sensor, {{"angle", "39"}, {"axis", axis}, {"distance", distance}});
      const cv::Mat image = sim::Renderer(sensor, plane.views[0].scene, Options()).Render(5).image;
      if (distance == "220" && axis == "0") middle = image;
      const SurfaceMeasurement m = MeasureSurface(sensor, {image}, {}, {}, {});
      if (m.plane.status != PlaneStatus::kOk) continue;
      ++ok;
      EXPECT_NEAR(m.plane.angle_deg, plane.truth["angle_deg"].get<double>(), 0.3);
      EXPECT_NEAR(m.plane.distance_mm, plane.truth["distance_mm"].get<double>(), 0.3);
    }
  }
  EXPECT_GE(ok, 3) << "most of these planes are within reach of the sensor";

  SensorParts parts = sensor.parts();
  const Eigen::Vector3d axis = sensor.camera_from_laser().linear() * Eigen::Vector3d::UnitX();
  const Eigen::Vector3d origin = sensor.camera_from_laser().translation();
  parts.laser_planes[1] = Plane::ThroughPoint(Eigen::AngleAxisd(0.5 * kRadPerDeg, axis) * parts.laser_planes[1].normal, origin);
  const Sensor wrong = Sensor::FromParts(parts);
  const SurfaceMeasurement m = MeasureSurface(wrong, {middle}, {}, {}, {});
  EXPECT_NE(m.plane.status, PlaneStatus::kOk) << "angle " << m.plane.angle_deg << "°, RMS " << m.plane.rms_mm << " mm";
  EXPECT_NE(m.plane.reason.find("do not lie on one plane"), std::string::npos) << m.plane.reason;
}

// Frames of a scan fused with their poses land on the true steps.
TEST(PointCloud, FusedScanLiesOnTheSteps) {
  const Sensor sensor = testing::SmallTestSensor();
  const sim::SimulationCase steps = sim::BuildBuiltinScene("steps", sensor, {{"frames", "5"}, {"sweep", "20"}});
  ASSERT_EQ(steps.views.size(), 5u);
  const std::vector<CloudPoint> cloud = ScanCloud(sensor, steps);
  Eigen::Isometry3d laser_from_specimen;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) laser_from_specimen.matrix()(r, c) = steps.truth["laser_from_specimen"][r][c];
  const Eigen::Isometry3d specimen_from_world = laser_from_specimen.inverse();
  // Per cell: the points well inside it, their median height against the truth.
  std::map<int, std::vector<double>> heights;
  std::set<int> frames;
  for (const CloudPoint& p : cloud) {
    const Eigen::Vector3d s = specimen_from_world * p.position;  // (u, v, height)
    for (size_t c = 0; c < steps.truth["cells"].size(); ++c) {
      const auto& cell = steps.truth["cells"][c];
      const double u0 = cell["u_mm"][0], u1 = cell["u_mm"][1], v0 = cell["v_mm"][0], v1 = cell["v_mm"][1];
      if (s.x() < u0 + 1.5 || s.x() > u1 - 1.5 || s.y() < v0 + 1.5 || s.y() > v1 - 1.5) continue;
      heights[static_cast<int>(c)].push_back(s.z() - cell["height_mm"].get<double>());
      frames.insert(p.frame);
    }
  }
  EXPECT_EQ(heights.size(), steps.truth["cells"].size()) << "every block is scanned";
  for (auto& [cell, errors] : heights) {
    std::sort(errors.begin(), errors.end());
    EXPECT_GT(errors.size(), 200u);
    EXPECT_NEAR(errors[errors.size() / 2], 0.0, 0.03) << "cell " << cell;  // the small sensor's points scatter by 0.13 mm
    EXPECT_GT(errors[errors.size() / 200], -0.6);
    EXPECT_LT(errors[errors.size() - 1 - errors.size() / 200], 0.6);
  }
  EXPECT_EQ(frames.size(), 5u);
}

TEST(Landing, SafeAndUnsafeGround) {
  const Sensor sensor = testing::SmallTestSensor();
  auto assess = [&](const std::string& angle, double footprint) {
    const sim::SimulationCase ground = sim::BuildBuiltinScene("plane", sensor, {{"angle", angle}, {"frames", "5"}, {"sweep", "40"}});
    std::vector<Eigen::Vector3d> points;
    for (const CloudPoint& p : ScanCloud(sensor, ground)) points.emplace_back(p.position.x(), p.position.y(), -p.position.z());
    HeightGridOptions grid_options;
    grid_options.cell_mm = 1.0;
    LandingOptions options;
    options.footprint_mm = footprint;
    options.up = Eigen::Vector3d::UnitZ();
    return AssessLanding(FitHeightGrid(points, grid_options), options);
  };
  const LandingAssessment flat = assess("3", 40);
  EXPECT_EQ(flat.verdict, LandingVerdict::kSafe) << flat.reason;
  EXPECT_NEAR(flat.slope_deg, 3.0, 0.3);
  const LandingAssessment steep = assess("25", 40);
  EXPECT_EQ(steep.verdict, LandingVerdict::kUnsafe);
  EXPECT_NE(steep.reason.find("slope"), std::string::npos);
  const LandingAssessment too_big = assess("3", 400);
  EXPECT_EQ(too_big.verdict, LandingVerdict::kUnknown);
}

TEST(Landing, AStepMakesGroundUnsafe) {
  std::vector<Eigen::Vector3d> points;
  for (double y = 0; y <= 50; y += 0.5)
    for (double x = 0; x <= 50; x += 0.5) points.emplace_back(x, y, x < 25 ? 0.0 : 30.0);
  const HeightGrid grid = FitHeightGrid(points, {});
  LandingOptions options;
  options.footprint_mm = 40;
  options.up = Eigen::Vector3d::UnitZ();
  const LandingAssessment a = AssessLanding(grid, options);
  EXPECT_EQ(a.verdict, LandingVerdict::kUnsafe);
  EXPECT_GT(a.largest_step_mm, 25.0);
}

TEST(Poses, ReadsQuaternionsAndRotationVectors) {
  const auto dir = std::filesystem::temp_directory_path();
  const std::string q = (dir / "monosl_poses_q.csv").string(), r = (dir / "monosl_poses_r.csv").string();
  std::ofstream(q) << "image,tx,ty,tz,qw,qx,qy,qz\na.png,1,2,3,1,0,0,0\nb.png,0,0,10,0.7071067811865476,0,0.7071067811865476,0\n";
  std::ofstream(r) << "image,tx,ty,tz,rx,ry,rz\nb.png,0,0,10,0,90,0\n";
  const auto pq = ReadPoses(q), pr = ReadPoses(r);
  ASSERT_EQ(pq.size(), 2u);
  EXPECT_EQ(pq[0].image, "a.png");
  EXPECT_LT((pq[1].world_from_laser.matrix() - pr[0].world_from_laser.matrix()).norm(), 1e-9);
  EXPECT_NEAR((pq[1].world_from_laser * Eigen::Vector3d(1, 0, 0)).z(), 10 - 1.0, 1e-9);
  const std::string bad = (dir / "monosl_poses_bad.csv").string();
  std::ofstream(bad) << "image,x,y,z\n";
  EXPECT_THROW(ReadPoses(bad), Error);
  std::ofstream(bad) << "image,tx,ty,tz,qw,qx,qy,qz\na.png,1,2,x,1,0,0,0\n";
  try {
    ReadPoses(bad);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("line 2, tz: 'x' is not a number"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace monosl::surface
