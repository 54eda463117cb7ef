#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "monosl/core/plane.h"

namespace monosl {

struct PlaneFit {
  bool ok = false;
  Plane plane;
  double rms_mm = 0.0;   // RMS distance of the inliers from the plane
  double peak_mm = 0.0;  // largest inlier distance
  std::vector<int> inliers;  // indices into the input points
};

// Total least-squares plane through points (the smallest principal axis of
// their scatter). Needs three points not on one line.
PlaneFit FitPlane(const std::vector<Eigen::Vector3d>& points);

// RANSAC with `iterations` seeded three-point samples, then least squares on
// the points within `inlier_mm` of the best sample, repeated until the
// inlier set settles. Deterministic for a given seed.
PlaneFit FitPlaneRobust(const std::vector<Eigen::Vector3d>& points, double inlier_mm, int iterations = 200,
                        uint64_t seed = 1);

struct LineFit {
  bool ok = false;
  Eigen::Vector3d point{0, 0, 0};      // the centroid
  Eigen::Vector3d direction{1, 0, 0};  // unit
  double rms_mm = 0.0;
};

// Total least-squares 3D line (the largest principal axis).
LineFit FitLine(const std::vector<Eigen::Vector3d>& points);

}  // namespace monosl
