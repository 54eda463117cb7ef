#include "monosl/core/laser_fan.h"

#include <gtest/gtest.h>

#include "monosl/core/error.h"

namespace monosl {
namespace {

PinholeCamera TestCamera() {
  Eigen::Matrix3d k;
  k << 2000, 0, 640, 0, 2000, 480, 0, 0, 1;
  return PinholeCamera(1280, 960, k);
}

// A fan in a known laser frame: planes through laser X at the given angles.
std::vector<Plane> FanPlanes(const Eigen::Isometry3d& camera_from_laser, const std::vector<double>& angles) {
  std::vector<Plane> planes;
  for (double a : angles) {
    const Eigen::Vector3d normal_laser(0.0, std::cos(a), -std::sin(a));  // ⟂ X and ⟂ (0, sin a, cos a)
    planes.push_back(Plane::ThroughPoint(normal_laser, Eigen::Vector3d::Zero()).TransformedBy(camera_from_laser));
  }
  return planes;
}

Eigen::Isometry3d TiltedLaserPose() {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  // Laser 40 mm above the camera, looking down at the scene, slightly rolled.
  t.linear() = (Eigen::AngleAxisd(0.02, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(-0.18, Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  t.translation() = Eigen::Vector3d(0.0, -40.0, 0.0);
  // Make the origin the axis point nearest the camera centre, as the frame defines it.
  const Eigen::Vector3d x = t.linear().col(0);
  t.translation() -= x.dot(t.translation()) * x;
  return t;
}

TEST(LaserFan, RecoversTheFrameTheFanWasBuiltIn) {
  const Eigen::Isometry3d truth = TiltedLaserPose();
  const std::vector<double> angles{-0.08, -0.04, 0.0, 0.04, 0.08};
  const LaserFrame frame = DeriveLaserFrame(TestCamera(), FanPlanes(truth, angles), 200.0);
  EXPECT_LT((frame.camera_from_laser.matrix() - truth.matrix()).norm(), 1e-9);
  EXPECT_EQ(frame.stripe_direction, StripeDirection::kAcross);
  ASSERT_EQ(frame.plane_angles_rad.size(), angles.size());
  for (size_t i = 0; i < angles.size(); ++i) EXPECT_NEAR(frame.plane_angles_rad[i], angles[i], 1e-12);
  EXPECT_LT(frame.axis_residual_mm, 1e-9);
}

TEST(LaserFan, AxisSignFollowsTheImageWhateverThePlaneOrientation) {
  const Eigen::Isometry3d truth = TiltedLaserPose();
  std::vector<Plane> planes = FanPlanes(truth, {-0.05, 0.0, 0.05});
  planes[1] = planes[1].Flipped();  // normals may point either way
  const LaserFrame frame = DeriveLaserFrame(TestCamera(), planes, 200.0);
  EXPECT_GT(frame.camera_from_laser.linear()(0, 0), 0.9);  // X along +image x
  EXPECT_LT((frame.camera_from_laser.matrix() - truth.matrix()).norm(), 1e-9);
}

TEST(LaserFan, StripesDownTheImage) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  // Laser to the left of the camera, X along camera +y.
  t.linear().col(2) = Eigen::Vector3d(0.2, 0, 1).normalized();
  t.linear().col(0) = Eigen::Vector3d::UnitY();
  t.linear().col(1) = t.linear().col(2).cross(t.linear().col(0));
  t.translation() = Eigen::Vector3d(-50, 0, 0);
  const LaserFrame frame = DeriveLaserFrame(TestCamera(), FanPlanes(t, {0.0}), 250.0);
  EXPECT_EQ(frame.stripe_direction, StripeDirection::kDown);
  EXPECT_GT(frame.camera_from_laser.linear()(1, 0), 0.99);
}

TEST(LaserFan, StripeDirectionFollowsTheLargerImageComponent) {
  EXPECT_EQ(StripeDirectionOf({10, 3}), StripeDirection::kAcross);
  EXPECT_EQ(StripeDirectionOf({-10, 3}), StripeDirection::kAcross);  // the sign does not matter
  EXPECT_EQ(StripeDirectionOf({2, -9}), StripeDirection::kDown);
  EXPECT_EQ(StripeDirectionOf({5, 5}), StripeDirection::kAcross);   // 45°: across
}

TEST(LaserFan, SinglePlaneConvention) {
  const Plane plane = Plane::ThroughPoint(Eigen::Vector3d(0, 0.98, -0.2), Eigen::Vector3d(0, -60, 0));
  const LaserFrame frame = DeriveLaserFrame(TestCamera(), {plane});
  const Eigen::Matrix3d r = frame.camera_from_laser.linear();
  EXPECT_NEAR(r.col(0).dot(plane.normal), 0.0, 1e-12);           // X in the plane
  EXPECT_NEAR(r.col(2).dot(plane.normal), 0.0, 1e-12);           // Z in the plane
  EXPECT_NEAR(std::abs(r.col(1).dot(plane.normal)), 1.0, 1e-12);  // Y its normal
  EXPECT_NEAR(plane.SignedDistance(frame.camera_from_laser.translation()), 0.0, 1e-12);
  EXPECT_GT(r(2, 2), 0.0);
  EXPECT_NEAR((frame.camera_from_laser.translation() - plane.PointNearestOrigin()).norm(), 0.0, 1e-12);
}

TEST(LaserFan, PlanesThatDoNotShareAnAxisShowAResidual) {
  std::vector<Plane> planes = FanPlanes(TiltedLaserPose(), {-0.05, 0.0, 0.05});
  planes[2].offset += 2.0;
  const LaserFrame frame = DeriveLaserFrame(TestCamera(), planes, 200.0);
  EXPECT_GT(frame.axis_residual_mm, 0.3);
}

TEST(LaserFan, RejectsParallelPlanesAndNoPlanes) {
  EXPECT_THROW(DeriveLaserFrame(TestCamera(), {}), Error);
  const Plane a{Eigen::Vector3d(0, 1, 0), 10};
  const Plane b{Eigen::Vector3d(0, 1, 0), 20};
  EXPECT_THROW(DeriveLaserFrame(TestCamera(), {a, b}), Error);
}

}  // namespace
}  // namespace monosl
