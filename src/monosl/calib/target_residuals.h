#pragma once

// Ceres residuals shared by the target pose and the laser refinement. All
// image quantities are undistorted normalised coordinates (x/z, y/z),
// scaled by the focal length so residuals read in pixels.
#include <ceres/rotation.h>
#include <Eigen/Core>

namespace monosl::calib {

// An edge point of a rectangle target against the projection of its side.
struct EdgeResidual {
  EdgeResidual(const Eigen::Vector2d& point, const Eigen::Vector3d& a, const Eigen::Vector3d& b, double scale)
      : point_(point), a_(a), b_(b), scale_(scale) {}
  template <typename T>
  bool operator()(const T* rotation, const T* translation, T* residual) const {
    T ca[3], cb[3];
    const T a[3] = {T(a_.x()), T(a_.y()), T(a_.z())}, b[3] = {T(b_.x()), T(b_.y()), T(b_.z())};
    ceres::AngleAxisRotatePoint(rotation, a, ca);
    ceres::AngleAxisRotatePoint(rotation, b, cb);
    for (int i = 0; i < 3; ++i) {
      ca[i] += translation[i];
      cb[i] += translation[i];
    }
    const T ax = ca[0] / ca[2], ay = ca[1] / ca[2], bx = cb[0] / cb[2], by = cb[1] / cb[2];
    const T dx = bx - ax, dy = by - ay;
    residual[0] = T(scale_) * ((T(point_.x()) - ax) * dy - (T(point_.y()) - ay) * dx) / ceres::sqrt(dx * dx + dy * dy);
    return true;
  }
  Eigen::Vector2d point_;
  Eigen::Vector3d a_, b_;
  double scale_;
};

// A chessboard corner against the projection of its board point.
struct CornerResidual {
  CornerResidual(const Eigen::Vector2d& point, const Eigen::Vector3d& board, double scale)
      : point_(point), board_(board), scale_(scale) {}
  template <typename T>
  bool operator()(const T* rotation, const T* translation, T* residual) const {
    const T p[3] = {T(board_.x()), T(board_.y()), T(board_.z())};
    T c[3];
    ceres::AngleAxisRotatePoint(rotation, p, c);
    for (int i = 0; i < 3; ++i) c[i] += translation[i];
    residual[0] = T(scale_) * (c[0] / c[2] - T(point_.x()));
    residual[1] = T(scale_) * (c[1] / c[2] - T(point_.y()));
    return true;
  }
  Eigen::Vector2d point_;
  Eigen::Vector3d board_;
  double scale_;
};

}  // namespace monosl::calib
