#pragma once

#include <Eigen/Core>
#include <vector>

#include "monosl/core/camera.h"

namespace monosl::sim {

// Undistorted rays (x/z, y/z) of a camera on a coarse pixel grid, interpolated
// bilinearly in between: inverting the distortion per sub-sample costs a
// Newton solve, while the map is smooth enough that a 4-px grid is accurate
// to about 1e-4 px for ordinary lenses.
class RayGrid {
 public:
  explicit RayGrid(const PinholeCamera& camera, int step_px = 4);

  // Normalised ray coordinates at a pixel position (OpenCV convention).
  Eigen::Vector2d At(double x, double y) const;
  // Bounds of the normalised coordinates over a block of pixels [x0,x1]×[y0,y1].
  void Bounds(double x0, double y0, double x1, double y1, Eigen::Vector2d* lo, Eigen::Vector2d* hi) const;

 private:
  const PinholeCamera& camera_;
  bool exact_linear_ = false;  // no distortion: the map is K⁻¹, no grid needed
  int step_ = 4;
  int nx_ = 0, ny_ = 0;
  double x_origin_ = -1.0, y_origin_ = -1.0;
  std::vector<Eigen::Vector2d> grid_;
};

}  // namespace monosl::sim
