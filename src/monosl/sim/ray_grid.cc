#include "monosl/sim/ray_grid.h"

#include <algorithm>
#include <cmath>

#include "monosl/core/error.h"

namespace monosl::sim {

RayGrid::RayGrid(const PinholeCamera& camera, int step_px) : camera_(camera), step_(step_px) {
  exact_linear_ = !camera.has_distortion();
  if (exact_linear_) return;
  // Cover [-1, size] so sub-samples at the very border interpolate, not extrapolate.
  nx_ = static_cast<int>(std::ceil((camera.width() + 1.0) / step_)) + 2;
  ny_ = static_cast<int>(std::ceil((camera.height() + 1.0) / step_)) + 2;
  grid_.resize(static_cast<size_t>(nx_) * ny_);
  for (int j = 0; j < ny_; ++j) {
    for (int i = 0; i < nx_; ++i) {
      const Eigen::Vector2d pixel(x_origin_ + i * step_, y_origin_ + j * step_);
      const auto normalised = camera.Undistort(pixel);
      if (!normalised) {
        throw Error("simulator: the lens distortion cannot be inverted at pixel (" + std::to_string(pixel.x()) + ", " +
                    std::to_string(pixel.y()) + "); check distortion_coefficients");
      }
      grid_[static_cast<size_t>(j) * nx_ + i] = *normalised;
    }
  }
}

Eigen::Vector2d RayGrid::At(double x, double y) const {
  if (exact_linear_) return camera_.PixelToNormalised(Eigen::Vector2d(x, y));
  const double gx = (x - x_origin_) / step_, gy = (y - y_origin_) / step_;
  const int i = std::clamp(static_cast<int>(gx), 0, nx_ - 2);
  const int j = std::clamp(static_cast<int>(gy), 0, ny_ - 2);
  const double fx = gx - i, fy = gy - j;
  const Eigen::Vector2d* row0 = &grid_[static_cast<size_t>(j) * nx_ + i];
  const Eigen::Vector2d* row1 = row0 + nx_;
  return (1 - fy) * ((1 - fx) * row0[0] + fx * row0[1]) + fy * ((1 - fx) * row1[0] + fx * row1[1]);
}

void RayGrid::Bounds(double x0, double y0, double x1, double y1, Eigen::Vector2d* lo, Eigen::Vector2d* hi) const {
  *lo = Eigen::Vector2d::Constant(1e300);
  *hi = Eigen::Vector2d::Constant(-1e300);
  // Sample the block's border densely enough to follow the map's curvature.
  const int n = 8;
  for (int k = 0; k <= n; ++k) {
    const double t = static_cast<double>(k) / n;
    for (const Eigen::Vector2d& p : {Eigen::Vector2d(x0 + t * (x1 - x0), y0), Eigen::Vector2d(x0 + t * (x1 - x0), y1),
                                     Eigen::Vector2d(x0, y0 + t * (y1 - y0)), Eigen::Vector2d(x1, y0 + t * (y1 - y0))}) {
      const Eigen::Vector2d r = At(p.x(), p.y());
      *lo = lo->cwiseMin(r);
      *hi = hi->cwiseMax(r);
    }
  }
}

}  // namespace monosl::sim
