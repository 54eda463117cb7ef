#include "monosl/triangulate/triangulate.h"

#include <cmath>
#include <string>

#include "monosl/core/error.h"
#include "monosl/core/geometry.h"

namespace monosl {

Triangulator::Triangulator(const Sensor& sensor) : sensor_(sensor), laser_from_camera_(sensor.laser_from_camera()) {}

TriangulatedPoint Triangulator::TriangulateRay(const Eigen::Vector3d& ray, int plane_index) const {
  if (plane_index < 0 || plane_index >= sensor_.plane_count()) {
    throw Error("triangulate: plane index " + std::to_string(plane_index) + " is outside 0…" +
                std::to_string(sensor_.plane_count() - 1));
  }
  return Intersect(ray, sensor_.laser_planes()[plane_index]);
}

TriangulatedPoint Triangulator::Intersect(const Eigen::Vector3d& ray, const Plane& plane) const {
  TriangulatedPoint out;
  const std::optional<Eigen::Vector3d> point = RayPlaneIntersection(Eigen::Vector3d::Zero(), ray, plane);
  if (!point || !(point->z() > 0.0)) return out;
  out.camera = *point;
  out.laser = laser_from_camera_ * out.camera;
  out.ray_plane_angle_rad = std::asin(std::min(1.0, std::abs(plane.normal.dot(ray)) / ray.norm()));
  out.ok = true;
  return out;
}

TriangulatedPoint Triangulator::TriangulateOnPlane(const Eigen::Vector2d& pixel, const Plane& plane_laser) const {
  const auto ray = sensor_.camera().PixelToRay(pixel);
  if (!ray) return {};
  return Intersect(*ray, plane_laser.TransformedBy(sensor_.camera_from_laser()));
}

TriangulatedPoint Triangulator::Triangulate(const Eigen::Vector2d& pixel, int plane) const {
  const auto ray = sensor_.camera().PixelToRay(pixel);
  // An invalid ray still goes through TriangulateRay so a bad plane index is reported.
  return TriangulateRay(ray.value_or(Eigen::Vector3d::Zero()), plane);
}

std::vector<TriangulatedPoint> Triangulator::Triangulate(const std::vector<Eigen::Vector2d>& pixels, int plane) const {
  std::vector<TriangulatedPoint> points;
  points.reserve(pixels.size());
  for (const auto& pixel : pixels) points.push_back(Triangulate(pixel, plane));
  return points;
}

std::vector<TriangulatedPoint> Triangulator::Triangulate(const std::vector<Eigen::Vector2d>& pixels,
                                                         const std::vector<int>& planes) const {
  if (pixels.size() != planes.size()) {
    throw Error("triangulate: " + std::to_string(pixels.size()) + " pixels but " + std::to_string(planes.size()) +
                " plane indices");
  }
  std::vector<TriangulatedPoint> points;
  points.reserve(pixels.size());
  for (size_t i = 0; i < pixels.size(); ++i) points.push_back(Triangulate(pixels[i], planes[i]));
  return points;
}

}  // namespace monosl
