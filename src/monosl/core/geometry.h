#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <optional>

#include "monosl/core/camera.h"
#include "monosl/core/plane.h"

namespace monosl {

// The t at which the line point + t·direction meets a plane, or nothing when
// the line runs parallel to it (|n·direction| ≤ 1e-12·|direction|: the
// tolerance scales with the direction's length) or any input is not finite.
// (Inline, and compared squared: the stripe code calls it per knot and plane.)
inline std::optional<double> LinePlaneParameter(const Eigen::Vector3d& point, const Eigen::Vector3d& direction, const Plane& plane) {
  const double denominator = plane.normal.dot(direction);
  // Written so that a NaN anywhere fails the test.
  if (!(denominator * denominator > 1e-24 * direction.squaredNorm())) return std::nullopt;
  const double t = -plane.SignedDistance(point) / denominator;
  if (!std::isfinite(t)) return std::nullopt;
  return t;
}

// Where the line point + t·direction (any t) meets a plane, or nothing when parallel.
std::optional<Eigen::Vector3d> LinePlaneIntersection(const Eigen::Vector3d& point, const Eigen::Vector3d& direction,
                                                     const Plane& plane);

// Where the ray origin + t·direction (t > 0) meets a plane, or nothing when
// it runs parallel to the plane or meets it behind its origin.
inline std::optional<Eigen::Vector3d> RayPlaneIntersection(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                                                           const Plane& plane) {
  const std::optional<double> t = LinePlaneParameter(origin, direction, plane);
  if (!t || !(*t > 0.0)) return std::nullopt;
  return origin + *t * direction;
}

// The camera-frame point where a pixel's (undistorted) ray meets a plane
// given in the camera frame, or nothing (no ray there, parallel, behind the camera).
std::optional<Eigen::Vector3d> PixelOnPlane(const PinholeCamera& camera, const Eigen::Vector2d& pixel, const Plane& plane_camera);

// The frame with unit X axis `x`, Z axis `z_hint` made orthogonal to X, Y = Z × X,
// and origin `origin`: the pose of that frame in the frame the vectors are given in.
Eigen::Isometry3d FrameFromAxes(const Eigen::Vector3d& origin, const Eigen::Vector3d& x, const Eigen::Vector3d& z_hint);

// The pose whose rotation has the columns x, y, z (assumed orthonormal) and the given origin.
Eigen::Isometry3d PoseFromColumns(const Eigen::Vector3d& x, const Eigen::Vector3d& y, const Eigen::Vector3d& z,
                                  const Eigen::Vector3d& origin);

// The angle between two directions (rad, 0…π).
double AngleBetween(const Eigen::Vector3d& a, const Eigen::Vector3d& b);

// The angle between two unsigned axes, e.g. plane normals (rad, 0…π/2).
double AngleBetweenAxes(const Eigen::Vector3d& a, const Eigen::Vector3d& b);

}  // namespace monosl
