#include "monosl/core/fitting.h"

#include <gtest/gtest.h>

#include <random>

#include "monosl/core/geometry.h"

namespace monosl {
namespace {

TEST(Fitting, PlaneThroughNoisyPointsWithOutliers) {
  const Plane truth = Plane::ThroughPoint(Eigen::Vector3d(0.1, -0.2, 1.0), Eigen::Vector3d(1, 2, 220));
  std::mt19937 random(4);
  std::normal_distribution<double> noise(0.0, 0.005);
  std::vector<Eigen::Vector3d> points;
  const Eigen::Vector3d u = truth.normal.unitOrthogonal(), v = truth.normal.cross(u);
  for (int i = 0; i < 400; ++i) {
    const double a = (i % 20) - 10.0, b = (i / 20) - 10.0;
    points.push_back(truth.PointNearestOrigin() + 3.0 * a * u + 2.0 * b * v + noise(random) * truth.normal);
  }
  for (int i = 0; i < 60; ++i) points.push_back(points[i * 5] + 2.0 * truth.normal);  // a reflection 2 mm off
  const PlaneFit plain = FitPlane(points);
  const PlaneFit robust = FitPlaneRobust(points, 0.05);
  ASSERT_TRUE(robust.ok);
  EXPECT_EQ(robust.inliers.size(), 400u);
  const double angle = AngleBetweenAxes(robust.plane.normal, truth.normal);
  EXPECT_LT(angle, 1e-4);
  EXPECT_NEAR(robust.rms_mm, 0.005, 0.001);
  EXPECT_GT(plain.rms_mm, 0.3);  // the least-squares fit alone is pulled off
}

TEST(Fitting, DegenerateInputsFail) {
  EXPECT_FALSE(FitPlane({{0, 0, 0}, {1, 0, 0}}).ok);
  EXPECT_FALSE(FitPlane({{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {3, 0, 0}}).ok);  // collinear
  EXPECT_FALSE(FitLine({{1, 1, 1}}).ok);
}

TEST(Fitting, LineDirection) {
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < 10; ++i) points.push_back(Eigen::Vector3d(1, 2, 3) + i * Eigen::Vector3d(0, 3, 4) / 5.0);
  const LineFit line = FitLine(points);
  ASSERT_TRUE(line.ok);
  EXPECT_NEAR(std::abs(line.direction.dot(Eigen::Vector3d(0, 0.6, 0.8))), 1.0, 1e-12);
  EXPECT_LT(line.rms_mm, 1e-6);
}

}  // namespace
}  // namespace monosl
