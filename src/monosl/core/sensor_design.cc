#include "monosl/core/sensor_design.h"

#include <algorithm>
#include <cmath>

#include "monosl/core/error.h"
#include "monosl/core/option_check.h"
#include "monosl/core/units.h"

namespace monosl {
namespace {

// Image height (fraction) the stripes may use over the whole working range,
// and how much wider than the band a stripe sweeps the spacing must be.
constexpr double kUsableFraction = 0.92;
constexpr double kBandClearance = 1.25;

}  // namespace

void SensorDesign::Check() const {
  const OptionCheck check("sensor design");
  check.Range("image_width", image_width, 16, 100000, "px");
  check.Range("image_height", image_height, 16, 100000, "px");
  check.Rule(pixel_pitch_um > 0.1 && pixel_pitch_um < 100.0, "pixel_pitch_um", pixel_pitch_um, "0.1…100 µm");
  check.Rule(focal_length_mm > 0.5 && focal_length_mm < 1000.0, "focal_length_mm", focal_length_mm, "0.5…1000 mm");
  check.Range("line_count", line_count, 1, 99);
  check.Rule(line_spacing_deg >= 0.0 && line_spacing_deg < 45.0, "line_spacing_deg", line_spacing_deg, "0 (automatic) … 45°");
  check.Rule(baseline_mm >= 0.0 && baseline_mm < 10000.0, "baseline_mm", baseline_mm, "0 (automatic) … 10000 mm");
  check.Rule(working_distance_mm > 1.0 && std::isfinite(working_distance_mm), "working_distance_mm", working_distance_mm,
             "above 1 mm");
  check.Rule(working_half_range_mm > 0.0 && working_half_range_mm < working_distance_mm, "working_half_range_mm",
             working_half_range_mm, "positive and below working_distance_mm");
  check.Rule(fan_angle_deg >= 0.0 && fan_angle_deg < 170.0, "fan_angle_deg", fan_angle_deg, "0 (automatic) … 170°");
}

Sensor DesignSensor(const SensorDesign& design) {
  design.Check();
  const bool across = design.direction == StripeDirection::kAcross;
  const double f = design.focal_length_mm / (design.pixel_pitch_um * 1e-3);
  const double extent_px = across ? design.image_height : design.image_width;   // where stripes move
  const double length_px = across ? design.image_width : design.image_height;  // along the stripes
  const double z_min = design.working_distance_mm - design.working_half_range_mm;
  const double z_max = design.working_distance_mm + design.working_half_range_mm;
  const double inverse_span = 1.0 / z_min - 1.0 / z_max;

  // A stripe's image sweeps f·b·(1/z_min − 1/z_max) px over the working range.
  const int n = design.line_count;
  double baseline = design.baseline_mm;
  if (baseline == 0.0) {
    const double band = n == 1 ? 0.6 * extent_px : kUsableFraction * extent_px / (kBandClearance * (n - 1) + 1.0);
    baseline = band / (f * inverse_span);
  }
  const double band_px = f * baseline * inverse_span;
  double spacing_rad = design.line_spacing_deg * kRadPerDeg;
  if (n > 1 && spacing_rad == 0.0) {
    // The widest spacing that keeps every line in the image over the range;
    // with the automatic baseline it leaves each band clear of the next.
    const double spacing_px = (kUsableFraction * extent_px - band_px) / (n - 1);
    if (!(spacing_px > 0.0)) {
      throw Error("sensor design: with a baseline of " + std::to_string(baseline).substr(0, 5) +
                  " mm a stripe sweeps the whole image over the working range; use a smaller baseline or range");
    }
    spacing_rad = std::atan(spacing_px / f);
  }

  // The middle plane meets the optical axis at z0 with 1/z0 the mean of the
  // range's inverse ends, so its stripe sweeps symmetrically about the centre.
  const double z0 = 2.0 / (1.0 / z_min + 1.0 / z_max);
  const double cx = 0.5 * (design.image_width - 1), cy = 0.5 * (design.image_height - 1);
  Eigen::Matrix3d k;
  k << f, 0, cx, 0, f, cy, 0, 0, 1;
  const PinholeCamera camera(design.image_width, design.image_height, k, design.distortion);

  // Camera-frame unit vectors: `along` the stripes, `across` them (the way the laser is offset).
  const Eigen::Vector3d along = across ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  const Eigen::Vector3d offset_axis = across ? Eigen::Vector3d::UnitY() : Eigen::Vector3d::UnitX();
  const Eigen::Vector3d origin = -baseline * offset_axis;
  const Eigen::Vector3d z_axis = (Eigen::Vector3d(0, 0, z0) - origin).normalized();
  Eigen::Isometry3d camera_from_laser = Eigen::Isometry3d::Identity();
  camera_from_laser.linear().col(0) = along;
  camera_from_laser.linear().col(2) = z_axis;
  camera_from_laser.linear().col(1) = z_axis.cross(along);
  camera_from_laser.translation() = origin;

  // Plane i at angle θ_i about X (laser frame), row 0 nearest the top/left of the image.
  SensorParts parts{camera, {}, camera_from_laser, WorkingRange{z_min, z_max}, design.pixel_pitch_um, {}, {}, {}};
  const Eigen::Vector3d y_axis = camera_from_laser.linear().col(1);
  // Order so that increasing index moves the stripe towards +offset_axis in the image.
  const double sign = y_axis.dot(offset_axis) >= 0.0 ? 1.0 : -1.0;
  for (int i = 0; i < n; ++i) {
    const double theta = sign * (i - 0.5 * (n - 1)) * spacing_rad;
    const Eigen::Vector3d in_plane = (std::cos(theta) * z_axis + std::sin(theta) * y_axis).normalized();
    const Eigen::Vector3d normal = along.cross(in_plane).normalized();
    parts.laser_planes.push_back(Plane::ThroughPoint(normal, origin));
  }
  if (n > 1) parts.line_spacing_deg = spacing_rad / kRadPerDeg;
  parts.laser_colour = design.laser_colour;
  // The fan must cover the image along the stripes at the nearest distance, with 2° to spare.
  const double half_field = std::atan(0.5 * length_px / f);
  parts.fan_angle_deg = design.fan_angle_deg > 0.0 ? design.fan_angle_deg : 2.0 * (half_field / kRadPerDeg + 2.0);
  return Sensor::FromParts(std::move(parts), nullptr, "sensor design");
}

SensorDesign BuiltinDesign(const std::string& name) {
  SensorDesign design;
  if (name == "thesis") {
    // A 10° triangulation angle: each line's band over the working range
    // overlaps its neighbours', and the lines' order tells them apart.
    design.baseline_mm = 40.0;
    return design;
  }
  if (name == "slip") {
    design.image_width = 1280;
    design.image_height = 960;
    design.pixel_pitch_um = 3.75;
    design.focal_length_mm = 8.0;
    design.line_count = 1;
    design.baseline_mm = 80.0;
    design.working_distance_mm = 650.0;
    design.working_half_range_mm = 350.0;
    return design;
  }
  throw Error("unknown built-in sensor '" + name + "'; the built-in sensors are: thesis, slip");
}

std::vector<std::string> BuiltinSensorNames() { return {"thesis", "slip"}; }

bool IsBuiltinSensor(const std::string& name) {
  const auto names = BuiltinSensorNames();
  return std::find(names.begin(), names.end(), name) != names.end();
}

Sensor BuiltinSensor(const std::string& name) { return DesignSensor(BuiltinDesign(name)); }

}  // namespace monosl
