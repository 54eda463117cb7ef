#include "monosl/core/geometry.h"

#include <algorithm>
#include <cmath>

namespace monosl {

std::optional<Eigen::Vector3d> LinePlaneIntersection(const Eigen::Vector3d& point, const Eigen::Vector3d& direction,
                                                     const Plane& plane) {
  const std::optional<double> t = LinePlaneParameter(point, direction, plane);
  if (!t) return std::nullopt;
  return point + *t * direction;
}

std::optional<Eigen::Vector3d> PixelOnPlane(const PinholeCamera& camera, const Eigen::Vector2d& pixel, const Plane& plane_camera) {
  const std::optional<Eigen::Vector3d> ray = camera.PixelToRay(pixel);
  if (!ray) return std::nullopt;
  return RayPlaneIntersection(Eigen::Vector3d::Zero(), *ray, plane_camera);
}

Eigen::Isometry3d PoseFromColumns(const Eigen::Vector3d& x, const Eigen::Vector3d& y, const Eigen::Vector3d& z,
                                  const Eigen::Vector3d& origin) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear().col(0) = x;
  t.linear().col(1) = y;
  t.linear().col(2) = z;
  t.translation() = origin;
  return t;
}

Eigen::Isometry3d FrameFromAxes(const Eigen::Vector3d& origin, const Eigen::Vector3d& x, const Eigen::Vector3d& z_hint) {
  const Eigen::Vector3d unit_x = x.normalized();
  const Eigen::Vector3d z = (z_hint - z_hint.dot(unit_x) * unit_x).normalized();
  return PoseFromColumns(unit_x, z.cross(unit_x), z, origin);
}

double AngleBetween(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  // atan2 of |a × b| and a · b keeps its precision near 0 and π, where acos loses it.
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

double AngleBetweenAxes(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const double angle = AngleBetween(a, b);
  return std::min(angle, M_PI - angle);
}

}  // namespace monosl
