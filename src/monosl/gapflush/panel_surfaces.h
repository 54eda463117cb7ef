#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "monosl/core/plane.h"
#include "monosl/core/sensor.h"
#include "monosl/gapflush/gapflush_types.h"
#include "monosl/gapflush/joint_crossings.h"

namespace monosl::gapflush {

// The two panels at the joint: their surfaces, the joint's direction and
// each stripe's edge points, refined together (docs/gapflush.md).
struct JointGeometry {
  bool ok = false;
  std::string reason;  // why not
  Plane reference_surface, measured_surface;     // laser frame, normals towards the sensor
  Eigen::Vector3d joint_direction{0, 1, 0};      // in the reference surface
  Eigen::Vector3d across_joint{1, 0, 0};         // t̂: in the reference surface, ⟂ joint, reference → measured
  bool joint_direction_assumed = false;          // one stripe: the sensor is taken to be square to the joint
  std::vector<Eigen::Vector3d> reference_edge, measured_edge;  // per crossing, laser frame
  std::vector<bool> edge_ok;                     // per crossing: its profile follows the rounded edge the others show
};

// Starts from the stripes' image ends on their laser planes, then alternates:
// each panel's surface from the profile points behind its edge points, the
// joint's direction from the edge points of both panels, and new edge points
// on the surfaces (sharp edges: the stripe end's ray on the surface; rounded
// edges: the outermost point of the fitted edge circle). With one stripe the
// surfaces are the planes through the profile lines square to the laser
// plane, and the joint is taken to run square to the stripe, as profiler panel
// tools do.
JointGeometry FitJointGeometry(const Sensor& sensor, const std::vector<JointCrossing>& crossings, const GapFlushOptions& options);

// The point where a pixel's ray meets a plane (laser frame), or NaN.
Eigen::Vector3d RayOnPlane(const Sensor& sensor, const Eigen::Vector2d& pixel, const Plane& plane_laser);

}  // namespace monosl::gapflush
