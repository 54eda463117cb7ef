#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <vector>

#include "monosl/core/camera.h"
#include "monosl/core/plane.h"

namespace monosl {

// How the laser stripes run in the image.
enum class StripeDirection {
  kAcross,  // roughly along image x: one centre per image column
  kDown,    // roughly along image y: one centre per image row
};
const char* ToString(StripeDirection direction);
// "across" or "down"; throws monosl::Error("stripe direction must be across or down, got 'x'").
StripeDirection StripeDirectionFromString(const std::string& name);

// How stripes run whose image direction is `along_image` (pixels, either sign):
// across when it leans more to image x than to y (ties too), else down.
StripeDirection StripeDirectionOf(const Eigen::Vector2d& along_image);

// The laser frame a fan of planes defines (docs/design.md, "The laser frame"):
// the planes share one line, the laser X axis, pointing the way the stripes
// run in the image; the origin is the point on that axis nearest the camera
// centre; Z lies in the middle of the fan, pointing at the scene; Y = Z × X.
struct LaserFrame {
  Eigen::Isometry3d camera_from_laser = Eigen::Isometry3d::Identity();
  StripeDirection stripe_direction = StripeDirection::kAcross;
  // Angle of each plane about the laser X axis, from laser Z towards laser Y (rad).
  std::vector<double> plane_angles_rad;
  // RMS distance of the planes from the common axis over ±100 mm along it (mm):
  // zero for planes that truly share one line.
  double axis_residual_mm = 0.0;
};

// Derives the laser frame from planes given in the camera frame. With one
// plane there is no shared axis: X is then the direction of the stripe on a
// surface facing the camera (n × camera z), the origin the foot of the
// perpendicular from the camera centre, Z in the plane towards the scene.
// `nominal_distance_mm` (along laser Z) is where the stripe direction is
// read; without it, the point where Z passes nearest the optical axis.
// Throws monosl::Error for no planes or planes that are parallel.
LaserFrame DeriveLaserFrame(const PinholeCamera& camera, const std::vector<Plane>& planes_camera,
                            std::optional<double> nominal_distance_mm = std::nullopt);

// Angles of the planes about the X axis of a given laser frame (rad), and the
// largest angle (rad) and distance (mm) by which a plane misses that axis.
struct FanFit {
  std::vector<double> plane_angles_rad;
  double worst_axis_angle_rad = 0.0;
  double worst_axis_distance_mm = 0.0;
};
FanFit FitFanToFrame(const std::vector<Plane>& planes_camera, const Eigen::Isometry3d& camera_from_laser);

// The in-plane direction of a plane perpendicular to `axis`, pointing at
// the scene (positive camera z).
Eigen::Vector3d InPlaneDirectionTowardScene(const Plane& plane, const Eigen::Vector3d& axis);

// A default nominal distance along laser Z: where the Z axis passes nearest
// the camera's optical axis (mm, clamped to at least 1 mm).
double NominalDistanceAlongZ(const Eigen::Isometry3d& camera_from_laser);

}  // namespace monosl
