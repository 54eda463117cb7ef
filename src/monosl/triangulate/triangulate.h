#pragma once

#include <Eigen/Core>
#include <vector>

#include "monosl/core/sensor.h"

namespace monosl {

// A stripe pixel turned into a 3D point (thesis eq. 5-5 … 5-9, 6-2 … 6-6,
// computed as the direct intersection of the pixel's undistorted ray with
// its laser plane rather than the normal equations of eq. 5-9).
struct TriangulatedPoint {
  bool ok = false;              // false: no intersection in front of the camera, or the pixel cannot be undistorted
  Eigen::Vector3d camera{0, 0, 0};  // mm, camera frame
  Eigen::Vector3d laser{0, 0, 0};   // mm, laser frame
  // Angle between the ray and the plane (rad): π/2 when the ray crosses the
  // plane squarely, near 0 for grazing intersections callers should reject.
  double ray_plane_angle_rad = 0.0;
};

// Triangulates stripe pixels against the laser planes of one sensor.
class Triangulator {
 public:
  explicit Triangulator(const Sensor& sensor);

  TriangulatedPoint Triangulate(const Eigen::Vector2d& pixel, int plane) const;
  // The same for a ray already in the camera frame (any length, z > 0).
  TriangulatedPoint TriangulateRay(const Eigen::Vector3d& ray_camera, int plane) const;
  std::vector<TriangulatedPoint> Triangulate(const std::vector<Eigen::Vector2d>& pixels, int plane) const;
  std::vector<TriangulatedPoint> Triangulate(const std::vector<Eigen::Vector2d>& pixels,
                                             const std::vector<int>& planes) const;
  // A pixel on any plane given in the laser frame (a fitted panel surface, say)
  // instead of one of the sensor's laser planes.
  TriangulatedPoint TriangulateOnPlane(const Eigen::Vector2d& pixel, const Plane& plane_laser) const;

  const Sensor& sensor() const { return sensor_; }

 private:
  // The ray (camera frame) met with a plane in the camera frame.
  TriangulatedPoint Intersect(const Eigen::Vector3d& ray_camera, const Plane& plane_camera) const;

  const Sensor& sensor_;
  Eigen::Isometry3d laser_from_camera_;
};

}  // namespace monosl
