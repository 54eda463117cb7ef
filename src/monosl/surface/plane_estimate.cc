#include "monosl/surface/plane_estimate.h"

#include <algorithm>
#include <cmath>
#include <set>

#include "monosl/core/error.h"
#include "monosl/core/fitting.h"
#include "monosl/core/geometry.h"
#include "monosl/core/option_check.h"
#include "monosl/core/units.h"

namespace monosl::surface {

void PlaneEstimateOptions::Check() const {
  const OptionCheck check("plane options");
  const double length = reference_axis.allFinite() ? reference_axis.norm() : NAN;
  check.Rule(length > 1e-9 && length < 1e9, "reference_axis", length, "a finite vector of length 1e-9…1e9");
  check.Rule(inlier_mm >= 0, "inlier_mm", inlier_mm, "≥ 0");
  check.Range("ransac_iterations", ransac_iterations, 1, 1e7);
  check.Range("min_points", min_points, 3, 1e9);
}

PlaneEstimate EstimatePlane(const std::vector<CloudPoint>& cloud, const PlaneEstimateOptions& options) {
  options.Check();
  PlaneEstimate out;
  out.points = static_cast<int>(cloud.size());
  std::set<std::pair<int, int>> stripes;
  for (const CloudPoint& p : cloud) stripes.insert({p.frame, p.plane});
  out.stripes = static_cast<int>(stripes.size());
  if (cloud.empty()) {
    out.status = PlaneStatus::kNoStripes;
    out.reason = "no laser stripe with a known laser line in the image";
    return out;
  }
  if (out.points < options.min_points) {
    out.status = PlaneStatus::kTooFewPoints;
    out.reason = "only " + std::to_string(out.points) + " stripe points, " + std::to_string(options.min_points) + " needed";
    return out;
  }
  std::vector<Eigen::Vector3d> points;
  points.reserve(cloud.size());
  for (const CloudPoint& p : cloud) points.push_back(p.position);
  if (out.stripes < 2) {
    out.status = PlaneStatus::kOneStripe;
    out.reason = "the points lie on one line (a single stripe): a plane needs two stripes or more";
    return out;
  }
  RobustPlaneOptions fitting;
  fitting.band_mm = options.inlier_mm;
  fitting.band_floor_mm = 0.01;
  fitting.iterations = options.ransac_iterations;
  fitting.seed = 11;
  const RobustPlaneFit robust = FitPlaneWithRefit(points, fitting);
  if (robust.status == RobustPlaneStatus::kOnOneLine) {
    out.status = PlaneStatus::kOneStripe;
    out.reason = "the points lie on one line (a single stripe): a plane needs two stripes or more";
    return out;
  }
  if (robust.status != RobustPlaneStatus::kOk) {
    out.status = PlaneStatus::kTooFewPoints;
    out.reason = "no plane holds enough of the points";
    return out;
  }
  const PlaneFit& fit = robust.fit;
  out.plane = fit.plane;  // its normal points towards the origin (the sensor)
  const Eigen::Vector3d axis = options.reference_axis.normalized();
  out.angle_deg = AngleBetweenAxes(out.plane.normal, axis) * kDegPerRad;
  out.distance_mm = std::abs(out.plane.offset);
  out.range_mm = LinePlaneParameter(Eigen::Vector3d::Zero(), axis, out.plane).value_or(std::numeric_limits<double>::infinity());
  out.rms_mm = fit.rms_mm;
  out.peak_mm = fit.peak_mm;
  out.inliers = static_cast<int>(fit.inliers.size());
  return out;
}

}  // namespace monosl::surface
