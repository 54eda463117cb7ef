#pragma once

#include <optional>
#include <vector>

#include "monosl/calib/laser_calibration.h"
#include "monosl/core/camera.h"
#include "monosl/core/plane.h"

namespace monosl::calib {

// Joint refinement by nonlinear least squares (Ceres) over image residuals
// (thesis 2.3.3 "refined", done as a bundle): the fan — its pose and each
// plane's angle about the shared laser X axis, or with a known spacing only
// the pose — and every target pose, against the target's own image evidence
// (rectangle edge points or chessboard corners) and the stripe points' image
// distance from where the planes put the stripes on the targets. A single
// plane is refined as a free plane. Returns the planes in the camera frame;
// updates the views' target poses.
std::vector<Plane> RefineLaser(const PinholeCamera& camera, const std::vector<Plane>& initial_planes,
                               std::vector<TargetView>* views, const LaserCalibrationOptions& options,
                               std::vector<double>* rms_px_per_plane);

}  // namespace monosl::calib
