#include "monosl/triangulate/triangulate.h"

#include <gtest/gtest.h>

#include "monosl/core/error.h"
#include "monosl/core/sensor_design.h"

namespace monosl {
namespace {

// The thesis module with a real lens: distortion matters for triangulation.
Sensor DistortedThesisSensor() {
  SensorParts parts = BuiltinSensor("thesis").parts();
  parts.camera = PinholeCamera(parts.camera.width(), parts.camera.height(), parts.camera.camera_matrix(),
                               {-0.09, 0.15, 2e-4, -1e-4, -0.05});
  return Sensor::FromParts(parts);
}

TEST(Triangulate, RecoversPointsOnEveryPlaneFromTheirPixels) {
  const Sensor sensor = DistortedThesisSensor();
  const Triangulator triangulator(sensor);
  double worst = 0.0;
  for (int plane = 0; plane < sensor.plane_count(); ++plane) {
    const double angle = sensor.plane_angles_rad()[plane];
    for (double z : {175.0, 220.0, 265.0}) {
      for (double x = -35.0; x <= 35.0; x += 5.0) {
        // A point of plane `plane`, given in the laser frame (the plane contains X).
        const Eigen::Vector3d truth_laser(x, z * std::tan(angle), z);
        const Eigen::Vector3d truth_camera = sensor.camera_from_laser() * truth_laser;
        ASSERT_NEAR(sensor.laser_planes()[plane].SignedDistance(truth_camera), 0.0, 1e-9);
        const Eigen::Vector2d pixel = sensor.camera().Project(truth_camera);
        if (!sensor.camera().Contains(pixel)) continue;
        const TriangulatedPoint p = triangulator.Triangulate(pixel, plane);
        ASSERT_TRUE(p.ok);
        worst = std::max({worst, (p.camera - truth_camera).norm(), (p.laser - truth_laser).norm()});
      }
    }
  }
  EXPECT_LT(worst, 1e-7);  // mm
}

TEST(Triangulate, MatchesAnalyticRayPlaneIntersection) {
  // A hand-made plane z = 200 + 0.5 y seen by an ideal camera: the ray through
  // pixel (u, v) is ((u−cx)/f, (v−cy)/f, 1), so z = 200 / (1 − 0.5 (v−cy)/f).
  SensorParts parts = BuiltinSensor("thesis").parts();
  parts.laser_planes = {Plane::ThroughPoint(Eigen::Vector3d(0, 0.5, -1), Eigen::Vector3d(0, 0, 200))};
  parts.camera_from_laser.reset();
  parts.working_range.reset();
  const Sensor sensor = Sensor::FromParts(parts);
  const Triangulator triangulator(sensor);
  const double f = sensor.camera().fx(), cx = sensor.camera().cx(), cy = sensor.camera().cy();
  for (const Eigen::Vector2d& pixel : {Eigen::Vector2d(100, 200), Eigen::Vector2d(2000, 1500), Eigen::Vector2d(cx, cy)}) {
    const double ry = (pixel.y() - cy) / f;
    const double z = 200.0 / (1.0 - 0.5 * ry);
    const TriangulatedPoint p = triangulator.Triangulate(pixel, 0);
    ASSERT_TRUE(p.ok);
    EXPECT_NEAR(p.camera.z(), z, 1e-9);
    EXPECT_NEAR(p.camera.x(), (pixel.x() - cx) / f * z, 1e-9);
    const Eigen::Vector3d ray = Eigen::Vector3d((pixel.x() - cx) / f, ry, 1).normalized();
    const Eigen::Vector3d n = Eigen::Vector3d(0, 0.5, -1).normalized();
    EXPECT_NEAR(p.ray_plane_angle_rad, std::asin(std::abs(n.dot(ray))), 1e-12);
  }
}

TEST(Triangulate, PixelsMeetAnyPlaneGivenInTheLaserFrame) {
  const Sensor sensor = DistortedThesisSensor();
  const Triangulator triangulator(sensor);
  // A panel tilted about both laser axes, 220 mm out along Z.
  const Plane panel_laser = Plane::ThroughPoint(Eigen::Vector3d(0.3, -0.1, -1.0), Eigen::Vector3d(0, 0, 220));
  const Eigen::Vector3d u = panel_laser.normal.unitOrthogonal(), v = panel_laser.normal.cross(u);
  int checked = 0;
  double worst = 0.0;
  for (double a = -30.0; a <= 30.0; a += 10.0) {
    for (double b = -20.0; b <= 20.0; b += 10.0) {
      const Eigen::Vector3d truth_laser = Eigen::Vector3d(0, 0, 220) + a * u + b * v;
      const Eigen::Vector3d truth_camera = sensor.camera_from_laser() * truth_laser;
      const Eigen::Vector2d pixel = sensor.camera().Project(truth_camera);
      if (!sensor.camera().Contains(pixel)) continue;
      const TriangulatedPoint p = triangulator.TriangulateOnPlane(pixel, panel_laser);
      ASSERT_TRUE(p.ok);
      worst = std::max({worst, (p.laser - truth_laser).norm(), (p.camera - truth_camera).norm()});
      ++checked;
    }
  }
  EXPECT_GE(checked, 20);
  EXPECT_LT(worst, 1e-7);  // mm
  // A plane behind the camera, in the laser frame: no point.
  const Eigen::Vector3d behind_camera = sensor.laser_from_camera() * Eigen::Vector3d(0, 0, -50);
  const Plane behind = Plane::ThroughPoint(sensor.camera_from_laser().linear().transpose() * Eigen::Vector3d::UnitZ(), behind_camera);
  EXPECT_FALSE(triangulator.TriangulateOnPlane(Eigen::Vector2d(0.5 * sensor.camera().width(), 0.5 * sensor.camera().height()), behind).ok);
}

TEST(Triangulate, GrazingAndBackwardIntersectionsAreFlagged) {
  SensorParts parts = BuiltinSensor("thesis").parts();
  // The plane y = 10 holds every ray whose y/z equals 10/z: rays parallel to it never meet it.
  parts.laser_planes = {Plane{Eigen::Vector3d(0, 1, 0), -10.0}};
  parts.camera_from_laser.reset();
  parts.working_range.reset();
  const Sensor sensor = Sensor::FromParts(parts);
  const Triangulator triangulator(sensor);
  const TriangulatedPoint parallel = triangulator.TriangulateRay(Eigen::Vector3d(0.1, 0.0, 1.0), 0);
  EXPECT_FALSE(parallel.ok);
  const TriangulatedPoint behind = triangulator.TriangulateRay(Eigen::Vector3d(0.0, -0.1, 1.0), 0);
  EXPECT_FALSE(behind.ok);
  const TriangulatedPoint grazing = triangulator.TriangulateRay(Eigen::Vector3d(0.0, 0.001, 1.0), 0);
  ASSERT_TRUE(grazing.ok);
  EXPECT_NEAR(grazing.ray_plane_angle_rad, std::asin(0.001 / std::sqrt(1 + 1e-6)), 1e-12);
  EXPECT_NEAR(grazing.camera.z(), 10000.0, 1e-6);
}

TEST(Triangulate, BatchAndPlaneIndexChecks) {
  const Sensor sensor = BuiltinSensor("thesis");
  const Triangulator triangulator(sensor);
  const std::vector<Eigen::Vector2d> pixels{sensor.StripePixelAt(0, 200), sensor.StripePixelAt(3, 240)};
  const auto points = triangulator.Triangulate(pixels, std::vector<int>{0, 3});
  ASSERT_EQ(points.size(), 2u);
  EXPECT_NEAR(points[0].laser.z(), 200.0, 1e-9);
  EXPECT_NEAR(points[1].laser.z(), 240.0, 1e-9);
  EXPECT_NEAR(points[1].laser.x(), 0.0, 1e-9);
  EXPECT_THROW(triangulator.Triangulate(pixels[0], 5), Error);
  EXPECT_THROW(triangulator.Triangulate(pixels[0], -1), Error);
  EXPECT_THROW(triangulator.Triangulate(pixels, std::vector<int>{0}), Error);
}

}  // namespace
}  // namespace monosl
