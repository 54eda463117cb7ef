#include "monosl/core/fitting.h"

#include <gtest/gtest.h>

#include <random>

#include "monosl/core/error.h"
#include "monosl/core/geometry.h"

namespace monosl {
namespace {

// A 60 × 40 mm patch of the plane `truth`, noise σ = 0.005 mm, and every
// fifth of its first `outliers` points copied `offset_mm` off it.
std::vector<Eigen::Vector3d> Patch(const Plane& truth, int outliers, double offset_mm = 3.0) {
  std::mt19937 random(4);
  std::normal_distribution<double> noise(0.0, 0.005);
  std::vector<Eigen::Vector3d> points;
  const Eigen::Vector3d u = truth.normal.unitOrthogonal(), v = truth.normal.cross(u);
  for (int i = 0; i < 400; ++i) {
    const double a = (i % 20) - 10.0, b = (i / 20) - 10.0;
    points.push_back(truth.PointNearestOrigin() + 3.0 * a * u + 2.0 * b * v + noise(random) * truth.normal);
  }
  for (int i = 0; i < outliers; ++i) points.push_back(points[i * 5] + offset_mm * truth.normal);
  return points;
}

TEST(Fitting, PlaneThroughNoisyPointsWithOutliers) {
  const Plane truth = Plane::ThroughPoint(Eigen::Vector3d(0.1, -0.2, 1.0), Eigen::Vector3d(1, 2, 220));
  const std::vector<Eigen::Vector3d> points = Patch(truth, 60, 2.0);  // with a reflection 2 mm off
  const PlaneFit plain = FitPlane(points);
  const PlaneFit robust = FitPlaneRobust(points, 0.05);
  ASSERT_TRUE(robust.ok);
  EXPECT_EQ(robust.inliers.size(), 400u);
  const double angle = AngleBetweenAxes(robust.plane.normal, truth.normal);
  EXPECT_LT(angle, 1e-4);
  EXPECT_NEAR(robust.rms_mm, 0.005, 0.001);
  EXPECT_GT(plain.rms_mm, 0.3);  // the least-squares fit alone is pulled off
}

TEST(Fitting, PlaneWithRefitFindsTheBandFromTheScatterAndFacesTheOrigin) {
  // The normal given points away from the origin: the fit must turn it round.
  const Plane truth = Plane::ThroughPoint(Eigen::Vector3d(0.1, -0.2, 1.0), Eigen::Vector3d(1, 2, 220));
  ASSERT_LT(truth.offset, 0);
  const RobustPlaneFit fit = FitPlaneWithRefit(Patch(truth, 40));
  ASSERT_EQ(fit.status, RobustPlaneStatus::kOk) << fit.reason;
  EXPECT_TRUE(fit.reason.empty());
  EXPECT_EQ(fit.fit.inliers.size(), 400u);
  EXPECT_GT(fit.fit.plane.offset, 0);
  EXPECT_LT(AngleBetween(fit.fit.plane.normal, -truth.normal), 1e-4);
  EXPECT_NEAR(fit.fit.plane.offset, -truth.offset, 0.002);
  EXPECT_NEAR(fit.fit.rms_mm, 0.005, 0.001);
  // The band is four robust σ of the first fit's residuals: wider than the noise, narrower than the outliers' 3 mm.
  EXPECT_GT(fit.band_mm, 4 * 0.005);
  EXPECT_LT(fit.band_mm, 3.0);
}

TEST(Fitting, PlaneWithRefitKeepsAFixedBandAndItsFloor) {
  const Plane truth = Plane::ThroughPoint(Eigen::Vector3d(0, 0, -1), Eigen::Vector3d(0, 0, 100));
  RobustPlaneOptions fixed;
  fixed.band_mm = 0.25;
  EXPECT_EQ(FitPlaneWithRefit(Patch(truth, 0), fixed).band_mm, 0.25);
  // Noise-free points: the derived band is the floor.
  std::vector<Eigen::Vector3d> exact;
  for (int i = 0; i < 25; ++i) exact.push_back(Eigen::Vector3d(i % 5, i / 5, 100));
  RobustPlaneOptions floored;
  floored.band_floor_mm = 0.07;
  const RobustPlaneFit fit = FitPlaneWithRefit(exact, floored);
  ASSERT_EQ(fit.status, RobustPlaneStatus::kOk);
  EXPECT_EQ(fit.band_mm, 0.07);
  EXPECT_NEAR(fit.fit.plane.offset, 100.0, 1e-9);
  EXPECT_NEAR(fit.fit.plane.normal.z(), -1.0, 1e-12);
}

TEST(Fitting, PlaneWithRefitSaysWhyItCannotFit) {
  EXPECT_EQ(FitPlaneWithRefit({{0, 0, 0}, {1, 0, 0}}).status, RobustPlaneStatus::kTooFewPoints);
  const RobustPlaneFit line = FitPlaneWithRefit({{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {3, 0, 0}});
  EXPECT_EQ(line.status, RobustPlaneStatus::kOnOneLine);
  EXPECT_FALSE(line.reason.empty());
  RobustPlaneOptions bad;
  bad.iterations = 0;
  EXPECT_THROW(FitPlaneWithRefit({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, bad), Error);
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
