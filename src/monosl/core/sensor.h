#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <vector>

#include "monosl/core/camera.h"
#include "monosl/core/laser_colour.h"
#include "monosl/core/laser_fan.h"
#include "monosl/core/plane.h"

namespace monosl {

struct WorkingRange {
  double min_mm = 0.0;
  double max_mm = 0.0;
  double nominal_mm() const { return 0.5 * (min_mm + max_mm); }
  bool Contains(double distance_mm) const { return distance_mm >= min_mm && distance_mm <= max_mm; }
};

// What a sensor is made of, before it is checked and its laser frame derived.
struct SensorParts {
  PinholeCamera camera;
  std::vector<Plane> laser_planes;  // camera frame; row 0 = top stripe (left for stripes down the image)
  std::optional<Eigen::Isometry3d> camera_from_laser;
  std::optional<WorkingRange> working_range;
  std::optional<double> pixel_pitch_um;    // for focal length in mm
  std::optional<double> fan_angle_deg;     // opening angle of each laser sheet along X
  std::optional<double> line_spacing_deg;  // nominal angle between adjacent sheets (datasheet)
  std::optional<LaserColour> laser_colour; // unset: detected from each frame
};

// Camera + laser fan + the pose between them: everything a measurement needs.
class Sensor {
 public:
  Sensor() = default;
  // Checks the parts and derives what is missing (the laser frame when
  // camera_from_laser is absent). Throws monosl::Error naming the problem;
  // appends recoverable oddities to `warnings`. `source` prefixes messages.
  static Sensor FromParts(SensorParts parts, std::vector<std::string>* warnings = nullptr,
                          const std::string& source = "sensor");

  const PinholeCamera& camera() const { return parts_.camera; }
  const std::vector<Plane>& laser_planes() const { return parts_.laser_planes; }
  int plane_count() const { return static_cast<int>(parts_.laser_planes.size()); }
  const Eigen::Isometry3d& camera_from_laser() const { return camera_from_laser_; }
  Eigen::Isometry3d laser_from_camera() const { return camera_from_laser_.inverse(); }
  bool camera_from_laser_given() const { return parts_.camera_from_laser.has_value(); }
  const std::optional<WorkingRange>& working_range() const { return parts_.working_range; }
  const std::optional<double>& pixel_pitch_um() const { return parts_.pixel_pitch_um; }
  const std::optional<double>& fan_angle_deg() const { return parts_.fan_angle_deg; }
  const std::optional<double>& line_spacing_deg() const { return parts_.line_spacing_deg; }
  LaserColour laser_colour() const { return parts_.laser_colour.value_or(LaserColour::kAuto); }
  StripeDirection stripe_direction() const { return stripe_direction_; }
  // Angle of each plane about the laser X axis (rad), from Z towards Y.
  const std::vector<double>& plane_angles_rad() const { return plane_angles_rad_; }
  // Plane i in the laser frame: it contains the laser X axis.
  Plane PlaneInLaser(int i) const;
  // Distance along laser Z used as the nominal working distance (mm).
  double nominal_distance_mm() const { return nominal_distance_mm_; }
  const SensorParts& parts() const { return parts_; }

  // Pixel where plane i's stripe lies on a surface facing the laser squarely
  // at `distance_mm` along laser Z (the point on laser Z's plane of the fan).
  Eigen::Vector2d StripePixelAt(int plane, double distance_mm) const;

 private:
  SensorParts parts_;
  Eigen::Isometry3d camera_from_laser_ = Eigen::Isometry3d::Identity();
  StripeDirection stripe_direction_ = StripeDirection::kAcross;
  std::vector<double> plane_angles_rad_;
  double nominal_distance_mm_ = 0.0;
};

}  // namespace monosl
