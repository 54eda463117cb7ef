#pragma once

#include <Eigen/Core>
#include <vector>

#include "monosl/core/plane.h"
#include "monosl/gapflush/joint_crossings.h"

namespace monosl::gapflush {

// One panel's rounded edge as the stripes cross it.
struct RoundedEdgeFit {
  bool ok = false;
  std::vector<Eigen::Vector3d> outermost;  // per stripe: the outermost point towards the gap, on its laser plane
  std::vector<double> rms_mm;              // per stripe: its arc points' distance from the fitted circle (NaN: none)
  std::vector<bool> used;                  // per stripe: its points took part in the fit
};

// The thesis's sliding circle (Fig. 5-9, eq. 5-4), on the triangulated
// profiles instead of image pixels. Coordinates are taken across the joint
// (u towards the gap, w below the panel surface, s along the joint), where a
// rounded edge of radius R is a circle whatever the angle at which a stripe
// crosses it. On each stripe a circle of radius R, tangent to the surface
// (centre R below it), slides across the joint; where most profile points lie
// on it is that stripe's first estimate. The edge is straight along the joint
// over the stripes' short span, so the circle's centre is then fitted by
// least squares to the arc points of all stripes as a line c(s) = a + b·s;
// stripes whose points stray from it are left out. A stripe's outermost
// point is the centre plus R towards the gap (docs/gapflush.md).
RoundedEdgeFit FitRoundedEdges(const std::vector<const std::vector<ProfilePoint>*>& profiles, const Plane& surface,
                               const Eigen::Vector3d& gapward, const Eigen::Vector3d& joint_direction, double radius,
                               const std::vector<Eigen::Vector3d>& edge_guesses, const std::vector<Plane>& laser_planes,
                               double surface_rms_mm);

}  // namespace monosl::gapflush
