#include "monosl/core/camera.h"

#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>

#include "monosl/core/error.h"

namespace monosl {
namespace {

PinholeCamera DistortedCamera(std::vector<double> distortion = {-0.12, 0.09, 4e-4, -3e-4, -0.02}) {
  Eigen::Matrix3d k;
  k << 1450.0, 0.0, 652.3, 0.0, 1452.5, 481.7, 0.0, 0.0, 1.0;
  return PinholeCamera(1280, 960, k, distortion);
}

TEST(PinholeCamera, ProjectAndUnprojectAreInversesOverTheWholeImage) {
  for (const auto& coefficients : std::vector<std::vector<double>>{
           {}, {-0.12, 0.09, 4e-4, -3e-4}, {-0.12, 0.09, 4e-4, -3e-4, -0.02},
           {0.3, -0.1, 1e-3, 2e-3, 0.05, 0.2, -0.05, 0.02},
           {-0.1, 0.05, 1e-4, -2e-4, 0.0, 0.0, 0.0, 0.0, 1e-3, -2e-4, 5e-4, 1e-4}}) {
    const PinholeCamera camera = DistortedCamera(coefficients);
    double worst = 0.0;
    for (double y = -0.5; y <= camera.height() - 0.5; y += 23.9) {
      for (double x = -0.5; x <= camera.width() - 0.5; x += 31.7) {
        const Eigen::Vector2d pixel(x, y);
        const auto ray = camera.PixelToRay(pixel);
        ASSERT_TRUE(ray.has_value()) << "at " << x << "," << y;
        for (double depth : {50.0, 1000.0}) {
          const Eigen::Vector2d back = camera.Project(*ray * depth);
          worst = std::max(worst, (back - pixel).norm());
        }
      }
    }
    EXPECT_LT(worst, 1e-6) << "with " << coefficients.size() << " coefficients";
  }
}

TEST(PinholeCamera, MatchesOpenCvProjectPoints) {
  const PinholeCamera camera = DistortedCamera({0.3, -0.1, 1e-3, 2e-3, 0.05, 0.2, -0.05, 0.02});
  std::vector<cv::Point3d> points;
  for (int i = 0; i < 50; ++i) points.emplace_back(-60.0 + 2.4 * i, 40.0 - 1.7 * i, 150.0 + 3.0 * i);
  std::vector<cv::Point2d> expected;
  cv::projectPoints(points, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), camera.CameraMatrixMat(), camera.DistortionMat(),
                    expected);
  for (size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector2d pixel = camera.Project(Eigen::Vector3d(points[i].x, points[i].y, points[i].z));
    EXPECT_NEAR(pixel.x(), expected[i].x, 1e-9);
    EXPECT_NEAR(pixel.y(), expected[i].y, 1e-9);
  }
}

TEST(PinholeCamera, DistortionJacobianMatchesFiniteDifferences) {
  const PinholeCamera camera = DistortedCamera({0.3, -0.1, 1e-3, 2e-3, 0.05, 0.2, -0.05, 0.02, 1e-3, -2e-4, 5e-4, 1e-4});
  for (const Eigen::Vector2d& x : {Eigen::Vector2d(0.1, -0.2), Eigen::Vector2d(-0.35, 0.28), Eigen::Vector2d(0.0, 0.0)}) {
    Eigen::Matrix2d jacobian;
    camera.Distort(x, &jacobian);
    const double h = 1e-7;
    for (int c = 0; c < 2; ++c) {
      Eigen::Vector2d step = Eigen::Vector2d::Zero();
      step[c] = h;
      const Eigen::Vector2d numeric = (camera.Distort(x + step) - camera.Distort(x - step)) / (2 * h);
      EXPECT_NEAR(jacobian(0, c), numeric.x(), 1e-6);
      EXPECT_NEAR(jacobian(1, c), numeric.y(), 1e-6);
    }
  }
}

TEST(PinholeCamera, BatchVersionsAgreeWithSinglePoints) {
  const PinholeCamera camera = DistortedCamera();
  std::vector<Eigen::Vector3d> points{{10, -5, 300}, {-40, 30, 250}, {0, 0, 100}};
  const auto pixels = camera.Project(points);
  const auto rays = camera.PixelToRay(pixels);
  for (size_t i = 0; i < points.size(); ++i) {
    EXPECT_LT((pixels[i] - camera.Project(points[i])).norm(), 1e-12);
    EXPECT_LT((rays[i] * points[i].z() - points[i]).norm(), 1e-8);
  }
  cv::Mat mat_points(3, 3, CV_32F);
  for (int i = 0; i < 3; ++i)
    for (int c = 0; c < 3; ++c) mat_points.at<float>(i, c) = static_cast<float>(points[i][c]);
  const cv::Mat mat_pixels = camera.Project(mat_points);
  ASSERT_EQ(mat_pixels.rows, 3);
  ASSERT_EQ(mat_pixels.cols, 2);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(mat_pixels.at<double>(i, 0), pixels[i].x(), 1e-3);
  cv::Mat two_channel(3, 1, CV_64FC2);
  for (int i = 0; i < 3; ++i) two_channel.at<cv::Vec2d>(i) = cv::Vec2d(pixels[i].x(), pixels[i].y());
  const cv::Mat mat_rays = camera.PixelToRay(two_channel);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(mat_rays.at<double>(i, 0), rays[i].x(), 1e-12);
  EXPECT_THROW(camera.Project(cv::Mat(3, 2, CV_64F)), Error);
}

TEST(PinholeCamera, PointsBehindTheCameraProjectToNaN) {
  const PinholeCamera camera = DistortedCamera();
  EXPECT_FALSE(camera.Project(Eigen::Vector3d(0, 0, -10)).allFinite());
  EXPECT_FALSE(camera.Project(Eigen::Vector3d(0, 0, 0)).allFinite());
}

TEST(PinholeCamera, RejectsInvalidParameters) {
  Eigen::Matrix3d k = Eigen::Matrix3d::Identity();
  EXPECT_THROW(PinholeCamera(0, 10, k), Error);
  k(0, 0) = -1;
  EXPECT_THROW(PinholeCamera(10, 10, k), Error);
  k(0, 0) = 100;
  k(1, 1) = 100;
  EXPECT_THROW(PinholeCamera(10, 10, k, {0.1, 0.2, 0.3}), Error);
}

}  // namespace
}  // namespace monosl

namespace monosl {
namespace {

// Values no lens has are typing errors, refused with the parameter named.
TEST(PinholeCamera, RefusesImplausibleParameters) {
  auto camera = [](double fx, double cx, std::vector<double> distortion) {
    Eigen::Matrix3d k;
    k << fx, 0, cx, 0, fx, 243, 0, 0, 1;
    return PinholeCamera(648, 486, k, std::move(distortion));
  };
  EXPECT_NO_THROW(camera(1800, 324, {-0.1, 0.05, 0, 0, 0}));
  auto message = [&](double fx, double cx, std::vector<double> d) {
    try {
      camera(fx, cx, d);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(message(1800, 1e300, {}).find("principal point"), std::string::npos);
  EXPECT_NE(message(1e-300, 324, {}).find("focal lengths"), std::string::npos);
  EXPECT_NE(message(1e9, 324, {}).find("focal lengths"), std::string::npos);
  EXPECT_NE(message(1800, 324, {1e9, 0, 0, 0, 0}).find("distortion"), std::string::npos);
  EXPECT_NE(message(1800, 324, {NAN, 0, 0, 0, 0}).find("distortion"), std::string::npos);
  // Strong barrel distortion that still reaches the corners (r = 0.225,
  // where r(1 − 2r²) still rises), and one that folds back before them
  // (r(1 − 50r²) peaks at r = 0.082).
  EXPECT_NO_THROW(camera(1800, 324, {-2, 0, 0, 0, 0}));
  const std::string folding = message(1800, 324, {-50, 0, 0, 0, 0});
  EXPECT_NE(folding.find("fold the image back on itself before pixel (0, 0)"), std::string::npos) << folding;
}

}  // namespace
}  // namespace monosl
