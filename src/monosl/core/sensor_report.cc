#include "monosl/core/sensor_report.h"

#include <cmath>

#include "monosl/core/geometry.h"
#include "monosl/core/units.h"

namespace monosl {
SensorReport DescribeSensor(const Sensor& sensor) {
  const PinholeCamera& camera = sensor.camera();
  SensorReport r;
  r.width = camera.width();
  r.height = camera.height();
  r.pixel_pitch_um = sensor.pixel_pitch_um();
  r.fx = camera.fx();
  r.fy = camera.fy();
  r.cx = camera.cx();
  r.cy = camera.cy();
  if (r.pixel_pitch_um) r.focal_length_mm = 0.5 * (r.fx + r.fy) * *r.pixel_pitch_um * 1e-3;
  r.distortion = camera.distortion();
  r.plane_count = sensor.plane_count();
  r.stripe_direction = sensor.stripe_direction();
  const auto& angles = sensor.plane_angles_rad();
  if (angles.size() >= 2) r.line_spacing_deg = std::abs(angles.back() - angles.front()) / (angles.size() - 1) * kDegPerRad;
  r.fan_angle_deg = sensor.fan_angle_deg();
  r.working_range = sensor.working_range();
  r.nominal_distance_mm = sensor.nominal_distance_mm();

  const Eigen::Isometry3d& camera_from_laser = sensor.camera_from_laser();
  const Eigen::Vector3d origin = camera_from_laser.translation();
  r.baseline_mm = origin.norm();
  const Eigen::Vector3d working_point = camera_from_laser * Eigen::Vector3d(0, 0, r.nominal_distance_mm);
  const Eigen::Vector3d camera_ray = working_point.normalized();
  const Eigen::Vector3d laser_ray = (working_point - origin).normalized();
  r.triangulation_angle_deg = AngleBetween(camera_ray, laser_ray) * kDegPerRad;

  // Resolution from the plane nearest the middle of the fan.
  const int middle = sensor.plane_count() / 2;
  const Plane& plane = sensor.laser_planes()[middle];
  const Eigen::Vector2d pixel = sensor.StripePixelAt(middle, r.nominal_distance_mm);
  const bool across = r.stripe_direction == StripeDirection::kAcross;
  const Eigen::Vector2d across_step = across ? Eigen::Vector2d(0, 1) : Eigen::Vector2d(1, 0);
  const Eigen::Vector2d along_step = across ? Eigen::Vector2d(1, 0) : Eigen::Vector2d(0, 1);
  const Eigen::Isometry3d laser_from_camera = sensor.laser_from_camera();
  const Eigen::Vector3d p0 = laser_from_camera * PixelOnPlane(camera, pixel - 0.5 * across_step, plane).value_or(Eigen::Vector3d::Constant(NAN));
  const Eigen::Vector3d p1 = laser_from_camera * PixelOnPlane(camera, pixel + 0.5 * across_step, plane).value_or(Eigen::Vector3d::Constant(NAN));
  r.depth_resolution_mm_per_px = std::abs(p1.z() - p0.z());
  const Eigen::Vector3d q0 = PixelOnPlane(camera, pixel - 0.5 * along_step, plane).value_or(Eigen::Vector3d::Constant(NAN));
  const Eigen::Vector3d q1 = PixelOnPlane(camera, pixel + 0.5 * along_step, plane).value_or(Eigen::Vector3d::Constant(NAN));
  r.lateral_resolution_mm_per_px = (q1 - q0).norm();

  const double depth = working_point.z();
  r.field_width_mm = camera.width() / camera.fx() * depth;
  r.field_height_mm = camera.height() / camera.fy() * depth;
  return r;
}

}  // namespace monosl
