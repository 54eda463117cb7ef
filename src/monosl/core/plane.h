#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace monosl {

// A plane n·p + d = 0 with unit normal n (millimetres).
struct Plane {
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  double offset = 0.0;

  static Plane FromCoefficients(const Eigen::Vector4d& abcd) {
    return Plane{abcd.head<3>(), abcd[3]};
  }
  // The plane through `point` with normal `normal` (normalised here).
  static Plane ThroughPoint(const Eigen::Vector3d& normal, const Eigen::Vector3d& point) {
    const Eigen::Vector3d n = normal.normalized();
    return Plane{n, -n.dot(point)};
  }

  Eigen::Vector4d Coefficients() const {
    Eigen::Vector4d c;
    c << normal, offset;
    return c;
  }
  double SignedDistance(const Eigen::Vector3d& p) const { return normal.dot(p) + offset; }
  Eigen::Vector3d Project(const Eigen::Vector3d& p) const { return p - SignedDistance(p) * normal; }
  // The point of the plane nearest the origin.
  Eigen::Vector3d PointNearestOrigin() const { return -offset * normal; }
  Plane Flipped() const { return Plane{-normal, -offset}; }

  // This plane expressed in frame b, given the pose b_from_a of its frame a.
  Plane TransformedBy(const Eigen::Isometry3d& b_from_a) const {
    const Eigen::Vector3d n = b_from_a.linear() * normal;
    const Eigen::Vector3d p = b_from_a * PointNearestOrigin();
    return Plane{n, -n.dot(p)};
  }
};

}  // namespace monosl
