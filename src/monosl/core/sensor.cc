#include "monosl/core/sensor.h"

#include <cmath>
#include <sstream>

#include "monosl/core/error.h"
#include "monosl/core/units.h"

namespace monosl {
namespace {

constexpr double kUnitTolerance = 1e-3;          // normals this close to unit length are normalised
constexpr double kAxisAngleToleranceRad = 1.75e-3;  // 0.1°
constexpr double kAxisDistanceToleranceMm = 0.1;
constexpr double kRigidTolerance = 1e-6;

std::string Format(double value, int precision = 3) {
  std::ostringstream s;
  s.precision(precision);
  s << std::fixed << value;
  return s.str();
}

void CheckPlanes(std::vector<Plane>& planes, std::vector<std::string>* warnings, const std::string& where) {
  if (planes.empty()) throw Error(where + ": laser_planes must have at least one row");
  for (size_t i = 0; i < planes.size(); ++i) {
    Plane& plane = planes[i];
    const std::string row = where + ": laser_planes row " + std::to_string(i);
    if (!plane.normal.allFinite() || !std::isfinite(plane.offset)) throw Error(row + " has a non-finite value");
    const double length = plane.normal.norm();
    if (length < 1e-9) throw Error(row + " has a zero normal (a, b, c)");
    if (std::abs(length - 1.0) > kUnitTolerance) {
      throw Error(row + ": normal (a, b, c) must be a unit vector, its length is " + Format(length, 6));
    }
    if (std::abs(length - 1.0) > 1e-12) {
      if (std::abs(length - 1.0) > 1e-9 && warnings) {
        warnings->push_back(row + ": normal length " + Format(length, 9) + " normalised to 1");
      }
      plane.normal /= length;
      plane.offset /= length;
    }
  }
}

void CheckRigid(const Eigen::Isometry3d& t, const std::string& where) {
  const Eigen::Matrix4d m = t.matrix();
  if (!m.allFinite()) throw Error(where + ": camera_from_laser has a non-finite value");
  if ((m.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).norm() > kRigidTolerance) {
    throw Error(where + ": camera_from_laser last row must be [0, 0, 0, 1]");
  }
  const Eigen::Matrix3d r = t.linear();
  const double orthogonality = (r.transpose() * r - Eigen::Matrix3d::Identity()).norm();
  if (orthogonality > kRigidTolerance * 100 || r.determinant() < 0.0) {
    throw Error(where + ": camera_from_laser rotation part is not a rotation (RᵀR ≠ I or det < 0, off by " +
                Format(orthogonality, 6) + ")");
  }
}

}  // namespace

Sensor Sensor::FromParts(SensorParts parts, std::vector<std::string>* warnings, const std::string& where) {
  CheckPlanes(parts.laser_planes, warnings, where);
  if (parts.working_range) {
    const WorkingRange& range = *parts.working_range;
    if (!std::isfinite(range.min_mm) || !std::isfinite(range.max_mm)) {
      throw Error(where + ": working_range_mm has a non-finite value");
    }
    if (!(range.min_mm > 0.0) || !(range.max_mm > range.min_mm)) {
      throw Error(where + ": working_range_mm must be [min, max] with 0 < min < max, got [" + Format(range.min_mm, 1) +
                  ", " + Format(range.max_mm, 1) + "]");
    }
  }
  for (const auto& [value, key] : {std::pair{parts.pixel_pitch_um, "pixel_pitch_um"},
                                   std::pair{parts.fan_angle_deg, "laser_fan_angle_deg"},
                                   std::pair{parts.line_spacing_deg, "laser_line_spacing_deg"}}) {
    if (value && !(std::isfinite(*value) && *value > 0.0)) {
      throw Error(where + ": " + key + " must be a positive number, got " + Format(*value));
    }
  }

  Sensor sensor;
  std::optional<double> nominal;
  if (parts.working_range) nominal = parts.working_range->nominal_mm();

  if (parts.camera_from_laser) {
    CheckRigid(*parts.camera_from_laser, where);
    Eigen::Isometry3d pose = *parts.camera_from_laser;
    pose.makeAffine();
    const FanFit fit = FitFanToFrame(parts.laser_planes, pose);
    for (size_t i = 0; i < parts.laser_planes.size(); ++i) {
      const FanFit single = FitFanToFrame({parts.laser_planes[i]}, pose);
      if (single.worst_axis_angle_rad > kAxisAngleToleranceRad || single.worst_axis_distance_mm > kAxisDistanceToleranceMm) {
        throw Error(where + ": laser_planes row " + std::to_string(i) +
                    " does not contain the laser X axis of camera_from_laser (off by " +
                    Format(single.worst_axis_angle_rad * kDegPerRad) + "° and " +
                    Format(single.worst_axis_distance_mm) +
                    " mm); recalibrate, or remove camera_from_laser to derive it from the planes");
      }
    }
    sensor.camera_from_laser_ = pose;
    sensor.plane_angles_rad_ = fit.plane_angles_rad;
    const double distance = nominal.value_or(NominalDistanceAlongZ(pose));
    const Eigen::Vector3d point = pose * Eigen::Vector3d(0.0, 0.0, distance);
    const Eigen::Vector2d d = parts.camera.Project(pose * Eigen::Vector3d(1.0, 0.0, distance)) - parts.camera.Project(point);
    sensor.stripe_direction_ = StripeDirectionOf(d);
  } else {
    const LaserFrame frame = DeriveLaserFrame(parts.camera, parts.laser_planes, nominal);
    if (frame.axis_residual_mm > kAxisDistanceToleranceMm) {
      throw Error(where + ": laser_planes do not share one axis (they miss the best common line by " +
                  Format(frame.axis_residual_mm) + " mm RMS); a fan laser's planes must meet in one line");
    }
    sensor.camera_from_laser_ = frame.camera_from_laser;
    sensor.plane_angles_rad_ = frame.plane_angles_rad;
    sensor.stripe_direction_ = frame.stripe_direction;
  }
  sensor.nominal_distance_mm_ = nominal.value_or(NominalDistanceAlongZ(sensor.camera_from_laser_));
  sensor.parts_ = std::move(parts);

  // docs/design.md, "The laser frame": row 0 is the stripe nearest the top of
  // the image (the left for stripes down the image) at the nominal working
  // distance, then onwards.
  const bool across = sensor.stripe_direction_ == StripeDirection::kAcross;
  double previous = -1e300;
  for (int i = 0; i < sensor.plane_count(); ++i) {
    const Eigen::Vector2d pixel = sensor.StripePixelAt(i, sensor.nominal_distance_mm_);
    const double position = across ? pixel.y() : pixel.x();
    if (!std::isfinite(position)) {
      throw Error(where + ": laser_planes row " + std::to_string(i) +
                  " does not reach the scene in front of the camera at the nominal working distance");
    }
    if (position <= previous) {
      throw Error(where + ": laser_planes rows must be ordered from the " + std::string(across ? "top" : "left") +
                  " stripe onwards; row " + std::to_string(i) + " lies " + (across ? "above" : "left of") +
                  " row " + std::to_string(i - 1) + " at the nominal working distance — reorder the rows");
    }
    previous = position;
  }
  return sensor;
}

Plane Sensor::PlaneInLaser(int i) const {
  return parts_.laser_planes.at(i).TransformedBy(laser_from_camera());
}

Eigen::Vector2d Sensor::StripePixelAt(int plane, double distance_mm) const {
  const double angle = plane_angles_rad_.at(plane);
  const Eigen::Vector3d point_laser(0.0, distance_mm * std::tan(angle), distance_mm);
  return camera().Project(camera_from_laser_ * point_laser);
}

}  // namespace monosl
