#include "monosl/core/geometry.h"

#include <gtest/gtest.h>

#include <cmath>

#include "monosl/core/units.h"

namespace monosl {
namespace {

TEST(Geometry, RayMeetsPlaneInFrontOnly) {
  const Plane z10{Eigen::Vector3d::UnitZ(), -10.0};  // z = 10
  const auto hit = RayPlaneIntersection(Eigen::Vector3d(1, 2, 0), Eigen::Vector3d(0, 0, 2), z10);
  ASSERT_TRUE(hit);
  EXPECT_NEAR((*hit - Eigen::Vector3d(1, 2, 10)).norm(), 0.0, 1e-12);
  EXPECT_FALSE(RayPlaneIntersection(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0, 0, -1), z10));  // behind
  EXPECT_FALSE(RayPlaneIntersection(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 0, 0), z10));   // parallel
}

TEST(Geometry, LineMeetsPlaneOnEitherSide) {
  // The plane x + y + z = 3 (unit normal) and the line (1, 1, 1) + t·(1, 0, 0): t = 0.
  const Plane diagonal = Plane::ThroughPoint(Eigen::Vector3d(1, 1, 1), Eigen::Vector3d(1, 1, 1));
  const auto t = LinePlaneParameter(Eigen::Vector3d(4, 1, 1), Eigen::Vector3d(2, 0, 0), diagonal);
  ASSERT_TRUE(t);
  EXPECT_NEAR(*t, -1.5, 1e-12);  // behind the point: a line, unlike a ray, still meets the plane
  const auto hit = LinePlaneIntersection(Eigen::Vector3d(4, 1, 1), Eigen::Vector3d(2, 0, 0), diagonal);
  ASSERT_TRUE(hit);
  EXPECT_NEAR((*hit - Eigen::Vector3d(1, 1, 1)).norm(), 0.0, 1e-12);
  EXPECT_FALSE(RayPlaneIntersection(Eigen::Vector3d(4, 1, 1), Eigen::Vector3d(2, 0, 0), diagonal));
}

TEST(Geometry, LineParallelToAPlaneOrNotFiniteMeetsNothing) {
  const Plane z10{Eigen::Vector3d::UnitZ(), -10.0};
  EXPECT_FALSE(LinePlaneIntersection(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 0, 0), z10));
  // The tolerance is relative to the direction's length: a short direction 1e-6 off
  // parallel still meets the plane, a long one 1e-13 off does not.
  EXPECT_TRUE(LinePlaneIntersection(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1e-6, 0, 1e-12), z10));
  EXPECT_FALSE(LinePlaneIntersection(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1e6, 0, 1e-7), z10));
  EXPECT_FALSE(LinePlaneIntersection(Eigen::Vector3d(0, 0, NAN), Eigen::Vector3d(0, 0, 1), z10));
  EXPECT_FALSE(RayPlaneIntersection(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0, NAN, 1), z10));
  EXPECT_FALSE(LinePlaneIntersection(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0, 0, 0), z10));
}

TEST(Geometry, PixelOnPlaneMatchesTheProjection) {
  Eigen::Matrix3d k;
  k << 800, 0, 320, 0, 800, 240, 0, 0, 1;
  const PinholeCamera camera(640, 480, k, {-0.1, 0.01, 0, 0, 0});
  const Plane tilted = Plane::ThroughPoint(Eigen::Vector3d(0.2, -0.3, -1.0), Eigen::Vector3d(5, -3, 250));
  const Eigen::Vector3d point(12, -20, 0);
  const Eigen::Vector3d on_plane = tilted.Project(Eigen::Vector3d(12, -20, 250));
  const auto found = PixelOnPlane(camera, camera.Project(on_plane), tilted);
  ASSERT_TRUE(found);
  EXPECT_NEAR((*found - on_plane).norm(), 0.0, 1e-6);
}

TEST(Geometry, FrameFromAxesIsRightHandedWithTheGivenX) {
  const Eigen::Isometry3d t = FrameFromAxes(Eigen::Vector3d(1, 2, 3), Eigen::Vector3d(2, 0, 0), Eigen::Vector3d(0.3, 0, 1));
  EXPECT_NEAR((t.linear().col(0) - Eigen::Vector3d::UnitX()).norm(), 0.0, 1e-12);
  EXPECT_NEAR((t.linear().col(2) - Eigen::Vector3d::UnitZ()).norm(), 0.0, 1e-12);
  EXPECT_NEAR(t.linear().determinant(), 1.0, 1e-12);
  EXPECT_NEAR((t.translation() - Eigen::Vector3d(1, 2, 3)).norm(), 0.0, 1e-12);
}

TEST(Geometry, AnglesBetweenDirectionsAndAxes) {
  EXPECT_NEAR(AngleBetween(Eigen::Vector3d::UnitX(), -Eigen::Vector3d::UnitX()) * kDegPerRad, 180.0, 1e-9);
  EXPECT_NEAR(AngleBetweenAxes(Eigen::Vector3d::UnitX(), -Eigen::Vector3d::UnitX()), 0.0, 1e-12);
  EXPECT_NEAR(AngleBetween(Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(1, 1e-9, 0)), 1e-9, 1e-15);  // precise near 0
}

}  // namespace
}  // namespace monosl
