#include "monosl/sim/stripe_truth.h"

#include <gtest/gtest.h>

#include "monosl/sim/builtin_scenes.h"
#include "monosl/sim/renderer.h"
#include "monosl/sim/specimen.h"
#include "monosl/testing/test_sensors.h"

namespace monosl::sim {
namespace {

std::vector<TruthPiece> PiecesOn(const std::vector<TruthPiece>& pieces, const Scene& scene, int plane,
                                 const std::string& surface) {
  std::vector<TruthPiece> out;
  for (const TruthPiece& p : pieces) {
    if (p.plane == plane && scene.primitives[p.points[p.points.size() / 2].primitive].name == surface) out.push_back(p);
  }
  return out;
}

// A thin occluder between the laser and a wall casts a shadow exactly where
// the rays from the emitter past its edges put it.
TEST(StripeTruth, ShadowsFallWhereTheGeometryPutsThem) {
  const Sensor sensor = testing::SmallTestSensor();
  Scene scene;
  Material white;
  Eigen::Isometry3d wall = Eigen::Isometry3d(Eigen::Translation3d(0, 0, 220));
  scene.primitives.push_back(Primitive::Rectangle("wall", wall, 400, 400, white));
  scene.primitives.push_back(
      Primitive::Rectangle("occluder", Eigen::Isometry3d(Eigen::Translation3d(0, 0, 150)), 10, 4, white));
  const auto pieces = TraceStripes(sensor, scene);
  const int middle = 2;  // its sheet contains laser Z
  const auto on_wall = PiecesOn(pieces, scene, middle, "wall");
  ASSERT_EQ(on_wall.size(), 2u);
  const double edge = 5.0 * 220.0 / 150.0;
  EXPECT_NEAR(on_wall[0].points.back().laser.x(), -edge, 1e-6);
  EXPECT_NEAR(on_wall[1].points.front().laser.x(), edge, 1e-6);
  const auto on_occluder = PiecesOn(pieces, scene, middle, "occluder");
  ASSERT_EQ(on_occluder.size(), 1u);
  EXPECT_NEAR(on_occluder[0].points.front().laser.x(), -5.0, 1e-6);
  EXPECT_NEAR(on_occluder[0].points.back().laser.x(), 5.0, 1e-6);
  // Lines that miss the occluder are not broken.
  EXPECT_EQ(PiecesOn(pieces, scene, 0, "wall").size(), 1u);

  // The rendered image is dark in the shadow and lit beside it.
  RenderOptions options = RenderOptions::Ideal();
  options.laser.sheet_sigma_mm = 0.2;
  const RenderedFrame frame = Renderer(sensor, scene, options).Render(1, true);
  auto laser_at = [&](double x_mm) {
    const Eigen::Vector2d pixel = sensor.camera().Project(sensor.camera_from_laser() * Eigen::Vector3d(x_mm, 0, 220));
    const int x = static_cast<int>(std::round(pixel.x())), y = static_cast<int>(std::round(pixel.y()));
    return static_cast<double>(frame.image.at<uint16_t>(y, x)) - frame.laser_off.at<uint16_t>(y, x);
  };
  EXPECT_LT(laser_at(edge - 1.0), 20.0);
  EXPECT_GT(laser_at(edge + 1.5), 10000.0);
}

TEST(StripeTruth, RadiusedEdgesBendTheStripeAlongTheArc) {
  const Sensor sensor = testing::SmallTestSensor();
  const double r = 2.0;
  const SimulationCase gapflush = BuildBuiltinScene("gapflush", sensor, {{"radius", "2"}, {"tilt_y", "-8"}});
  const Scene& scene = gapflush.views[0].scene;
  const auto pieces = TraceStripes(sensor, scene);
  SpecimenPlacement placement;
  placement.tilt_y_deg = -8;
  const Eigen::Isometry3d specimen_from_laser = placement.LaserFromSpecimen().inverse();
  int arc_points = 0;
  for (const TruthPiece& piece : pieces) {
    for (const TruthPoint& p : piece.points) {
      if (scene.primitives[p.primitive].name != "reference_edge_right") continue;
      const Eigen::Vector3d s = specimen_from_laser * p.laser;  // (u, v, w)
      EXPECT_NEAR(std::hypot(s.x() + r, s.z() + r), r, 1e-9);
      EXPECT_GE(s.x(), -r - 1e-9);
      ++arc_points;
    }
  }
  EXPECT_GT(arc_points, 5 * 20) << "each line should cross the rounded edge";
}

TEST(StripeTruth, SharpEdgeEndsAreExact) {
  const Sensor sensor = testing::SmallTestSensor();
  const SimulationCase gapflush = BuildBuiltinScene("gapflush", sensor, {{"gap", "3"}, {"spin", "4"}});
  const Scene& scene = gapflush.views[0].scene;
  const auto pieces = TraceStripes(sensor, scene);
  SpecimenPlacement placement;
  placement.spin_deg = 4;
  const Eigen::Isometry3d specimen_from_laser = placement.LaserFromSpecimen().inverse();
  for (int plane = 0; plane < sensor.plane_count(); ++plane) {
    const auto reference = PiecesOn(pieces, scene, plane, "reference_top");
    ASSERT_EQ(reference.size(), 1u) << "plane " << plane;
    EXPECT_NEAR((specimen_from_laser * reference[0].points.back().laser).x(), 0.0, 1e-6);
  }
}

}  // namespace
}  // namespace monosl::sim
