#pragma once

#include <opencv2/core.hpp>
#include <Eigen/Core>
#include <optional>
#include <vector>

namespace monosl {

// A pinhole camera with OpenCV's lens distortion model (Brown–Conrady radial,
// tangential, rational and thin-prism terms: k1 k2 p1 p2 [k3 [k4 k5 k6 [s1 s2 s3 s4]]]).
// Pixel coordinates follow OpenCV: the centre of the top-left pixel is (0, 0).
class PinholeCamera {
 public:
  PinholeCamera() = default;
  // Throws monosl::Error if the size, matrix or coefficient count is invalid.
  PinholeCamera(int width, int height, const Eigen::Matrix3d& camera_matrix,
                std::vector<double> distortion = {});

  int width() const { return width_; }
  int height() const { return height_; }
  const Eigen::Matrix3d& camera_matrix() const { return k_; }
  double fx() const { return k_(0, 0); }
  double fy() const { return k_(1, 1); }
  double cx() const { return k_(0, 2); }
  double cy() const { return k_(1, 2); }
  double skew() const { return k_(0, 1); }
  const std::vector<double>& distortion() const { return distortion_; }
  bool has_distortion() const;

  // True if the pixel lies on the sensor (within half a pixel of the border).
  bool Contains(const Eigen::Vector2d& pixel) const;

  // Pixel of a point in the camera frame; the point must lie in front (z > 0).
  Eigen::Vector2d Project(const Eigen::Vector3d& point_camera) const;
  // Undistorted normalised coordinates (x/z, y/z) of a pixel, or nothing if
  // the distortion model cannot be inverted there (far outside its valid region).
  std::optional<Eigen::Vector2d> Undistort(const Eigen::Vector2d& pixel) const;
  // Ray through a pixel, as (x, y, 1) in the camera frame; see Undistort.
  std::optional<Eigen::Vector3d> PixelToRay(const Eigen::Vector2d& pixel) const;
  // Pixel a lens without distortion would record for the same ray (K · ray).
  std::optional<Eigen::Vector2d> UndistortPixel(const Eigen::Vector2d& pixel) const;

  // Normalised coordinates after distortion, with the Jacobian d(out)/d(in) if asked.
  Eigen::Vector2d Distort(const Eigen::Vector2d& normalised, Eigen::Matrix2d* jacobian = nullptr) const;
  Eigen::Vector2d NormalisedToPixel(const Eigen::Vector2d& distorted_normalised) const;
  Eigen::Vector2d PixelToNormalised(const Eigen::Vector2d& pixel) const;

  // Batch versions. Points that cannot be handled come back as NaN.
  std::vector<Eigen::Vector2d> Project(const std::vector<Eigen::Vector3d>& points_camera) const;
  std::vector<Eigen::Vector3d> PixelToRay(const std::vector<Eigen::Vector2d>& pixels) const;
  // cv::Mat batches: N×3 (or N×1 3-channel) points → N×2 CV_64F pixels, and
  // N×2 (or N×1 2-channel) pixels → N×3 CV_64F rays; float or double input.
  cv::Mat Project(const cv::Mat& points_camera) const;
  cv::Mat PixelToRay(const cv::Mat& pixels) const;

  cv::Mat CameraMatrixMat() const;
  cv::Mat DistortionMat() const;

 private:
  int width_ = 0;
  int height_ = 0;
  Eigen::Matrix3d k_ = Eigen::Matrix3d::Identity();
  Eigen::Matrix3d k_inverse_ = Eigen::Matrix3d::Identity();
  std::vector<double> distortion_;  // always 0, 4, 5, 8 or 12 entries
  double coefficient(int i) const { return i < static_cast<int>(distortion_.size()) ? distortion_[i] : 0.0; }
};

}  // namespace monosl
