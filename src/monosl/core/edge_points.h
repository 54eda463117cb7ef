#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <functional>
#include <opencv2/core.hpp>
#include <optional>
#include <vector>

#include "monosl/core/bilinear.h"
#include "monosl/core/camera.h"

namespace monosl {

struct EdgeSampling {
  double step_px = 1.0;           // spacing of the samples along the side
  double end_margin = 0.12;       // share of the side left out at each end (near the vertices)
  int profile_half_px = 6;        // the crossing is searched this far either side of the side's course
  double min_contrast = 0.3;      // a sample counts when its light − dark levels reach this share of `contrast`
};

// Sub-pixel points where the image crosses half-way between its dark and
// light levels along a straight side from `a` to `b` (a dark region's
// border on a light background): profiles across the side, the crossing
// interpolated linearly. `dark_side` is any point on the dark side. Samples
// for which `skip` returns true are left out (e.g. where a laser stripe
// crosses the edge).
std::vector<Eigen::Vector2d> EdgePointsAlong(const cv::Mat& image_float, const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                                             const Eigen::Vector2d& dark_side, double contrast,
                                             const EdgeSampling& sampling = {},
                                             const std::function<bool(const Eigen::Vector2d&)>& skip = {});

// A straight line fitted to image points in undistorted pixels.
struct ImageLine {
  Eigen::Vector3d homogeneous{0, 0, 1};  // a·x + b·y + c = 0 with (a, b) unit
  Eigen::Vector2d centroid{0, 0};        // undistorted pixels
  Eigen::Vector2d direction{1, 0};       // unit
  double length_px = 0.0;                // extent of the points along the line
  double rms_px = 0.0;                   // the points' distance from it
  int count = 0;
};

// Total least squares in undistorted pixels; points farther than
// max(`reject_sigma`·rms, 0.3 px) are then dropped and the line refitted.
// Empty with fewer than `min_points` points.
std::optional<ImageLine> FitImageLine(const std::vector<Eigen::Vector2d>& pixels, const PinholeCamera& camera,
                                      double reject_sigma = 3.0, int min_points = 5);

// The homogeneous line through two points, and two lines' intersection.
inline Eigen::Vector3d LineThrough(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return Eigen::Vector3d(a.x(), a.y(), 1).cross(Eigen::Vector3d(b.x(), b.y(), 1));
}
std::optional<Eigen::Vector2d> Intersect(const Eigen::Vector3d& line_a, const Eigen::Vector3d& line_b);

}  // namespace monosl
