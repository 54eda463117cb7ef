#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <string>

#include "monosl/core/plane.h"
#include "monosl/core/sensor.h"
#include "monosl/slip/features.h"

namespace monosl::slip {

// The grasped object's face in the camera frame, from a partly visible
// rectangle and the laser line across it (thesis 4.2.1, 4.2.2).
struct FacePose {
  // kOk when the pose was estimated; until then, and on failure, why not.
  SlipStatus status = SlipStatus::kNoRectangle;
  std::string reason = "not estimated yet";
  bool ok() const { return status == SlipStatus::kOk; }
  Plane face;                                  // camera frame, normal away from the camera
  std::array<Eigen::Vector3d, 2> corners;      // P1, P2: the visible vertices
  std::array<Eigen::Vector3d, 2> crossings;    // P5, P6: the laser on the sides
  double edge_length_mm = 0.0;                 // |P1P2|, the visible edge (eq. 4-19)
  // The object frame: origin at the middle of P1P2 (the reference point),
  // X along P1 → P2, Y along the sides away from the visible edge, Z into
  // the face. Fixed to the object, unlike P5 and P6, which stay with the laser.
  Eigen::Isometry3d camera_from_object = Eigen::Isometry3d::Identity();
  Eigen::Vector3d reference() const { return camera_from_object.translation(); }
  double skew_deg = 0.0;  // how far the direct solution's corner was from square (before the right angle is imposed)
  double rms_px = 0.0;    // the fitted rectangle's sides and laser line against the image lines
};

struct PoseOptions {
  bool refine = true;             // least squares with the right angle imposed
  double max_rms_px = 1.0;        // above this the lines do not fit one rectangle: status "inconsistent"
  void Check() const;             // throws monosl::Error naming the field and its range
};

// The pose, or a status saying why there is none: the features' own status
// (kNoRectangle, kNoLaser, kLaserMissesRectangle) when they were not found,
// kInconsistent when the lines do not fit one flat rectangle in front of the
// camera (parallel edges, the laser along the sides, a fit that does not
// converge or leaves more than max_rms_px).
FacePose EstimateFacePose(const SlipFeatures& features, const Sensor& sensor, const PoseOptions& options = {});

}  // namespace monosl::slip
