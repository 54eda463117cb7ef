#pragma once

#include <Eigen/Core>
#include <limits>
#include <string>
#include <vector>

#include "monosl/core/plane.h"
#include "monosl/surface/point_cloud.h"

namespace monosl::surface {

struct PlaneEstimateOptions {
  Eigen::Vector3d reference_axis{0, 0, 1};  // the angle is measured from this (laser Z: facing the sensor squarely is 0°)
  double inlier_mm = 0.0;                   // RANSAC inlier band; 0 = four times the points' scatter
  int ransac_iterations = 200;
  int min_points = 50;
  void Check() const;
};

enum class PlaneStatus {
  kOk,
  kNoStripes,     // no stripe with a known laser line
  kTooFewPoints,  // fewer points than options.min_points, or no plane fits them
  kOneStripe,     // all points on one stripe: the plane's tilt about it is unknown
  kAmbiguous,     // the stripes' laser lines are not decided (surface_measurement)
  kOutOfRange,    // the surface lies outside the sensor's working range (surface_measurement)
};

struct PlaneEstimate {
  PlaneStatus status = PlaneStatus::kOk;
  std::string reason;
  Plane plane;                                   // laser (or common) frame, normal towards the sensor
  double angle_deg = std::numeric_limits<double>::quiet_NaN();    // between the surface and the reference direction
  double distance_mm = std::numeric_limits<double>::quiet_NaN();  // perpendicular, from the frame's origin
  double range_mm = std::numeric_limits<double>::quiet_NaN();     // from the origin to the plane along the reference axis
  double rms_mm = std::numeric_limits<double>::quiet_NaN();       // flatness: RMS residual of the inliers
  double peak_mm = std::numeric_limits<double>::quiet_NaN();      // largest inlier residual
  int points = 0, inliers = 0, stripes = 0;
};

// Robust plane through a cloud (RANSAC, then least squares on the inliers),
// and its angle, distance and range (thesis 6.1, Table 6-1). The angle is
// between the surface's normal and the reference axis, 0° when the surface
// faces along it; the range is where the axis meets the plane.
PlaneEstimate EstimatePlane(const std::vector<CloudPoint>& cloud, const PlaneEstimateOptions& options = {});

}  // namespace monosl::surface
