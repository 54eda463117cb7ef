#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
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

// How FitPlaneWithRefit sets its inlier band and draws its samples.
struct RobustPlaneOptions {
  double band_mm = 0.0;         // inlier band (mm); 0 = derived from the points' own scatter, as below
  double noise_factor = 4.0;    // derived band: this many robust σ of a least-squares fit's residuals …
  double band_floor_mm = 0.02;  // … and at least this wide (mm)
  int iterations = 200;         // RANSAC three-point samples
  uint64_t seed = 1;            // the samples' seed: the same points and seed give the same plane

  void Check() const;
};

enum class RobustPlaneStatus {
  kOk,
  kTooFewPoints,  // fewer than three points
  kOnOneLine,     // the points lie on one line: no plane is determined
  kNoConsensus,   // no sampled plane holds three points within the band
};

struct RobustPlaneFit {
  RobustPlaneStatus status = RobustPlaneStatus::kTooFewPoints;
  std::string reason;  // empty when ok
  PlaneFit fit;        // the refit on the inliers; its normal points towards the origin (offset ≥ 0)
  double band_mm = 0.0;  // the inlier band used
};

// A plane through points with outliers: a least-squares fit, an inlier band
// from the spread of its residuals (unless options.band_mm fixes one), the
// RANSAC fit with least-squares refits of FitPlaneRobust in that band, and the
// normal turned towards the origin (the sensor, for points in its frames).
RobustPlaneFit FitPlaneWithRefit(const std::vector<Eigen::Vector3d>& points, const RobustPlaneOptions& options = {});

struct LineFit {
  bool ok = false;
  Eigen::Vector3d point{0, 0, 0};      // the centroid
  Eigen::Vector3d direction{1, 0, 0};  // unit
  double rms_mm = 0.0;
};

// Total least-squares 3D line (the largest principal axis).
LineFit FitLine(const std::vector<Eigen::Vector3d>& points);

}  // namespace monosl
