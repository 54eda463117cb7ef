#pragma once

#include <optional>
#include <vector>

#include "monosl/core/sensor.h"

namespace monosl {

// The numbers a person checks first about a sensor (`monosl sensor show`).
struct SensorReport {
  int width = 0, height = 0;
  std::optional<double> pixel_pitch_um;
  double fx = 0, fy = 0, cx = 0, cy = 0;
  std::optional<double> focal_length_mm;  // needs the pixel pitch
  std::vector<double> distortion;
  int plane_count = 0;
  StripeDirection stripe_direction = StripeDirection::kAcross;
  std::optional<double> line_spacing_deg;  // mean angle between adjacent planes
  std::optional<double> fan_angle_deg;
  double baseline_mm = 0;                 // camera centre to the laser X axis
  double triangulation_angle_deg = 0;     // camera ray vs laser ray at the nominal working point
  std::optional<WorkingRange> working_range;
  double nominal_distance_mm = 0;
  double depth_resolution_mm_per_px = 0;  // along laser Z, one pixel across the stripe
  double lateral_resolution_mm_per_px = 0;  // one pixel along the stripe
  double field_width_mm = 0, field_height_mm = 0;  // at the nominal distance
};

SensorReport DescribeSensor(const Sensor& sensor);

}  // namespace monosl
