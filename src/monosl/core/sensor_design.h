#pragma once

#include <optional>
#include <string>
#include <vector>

#include "monosl/core/sensor.h"

namespace monosl {

// Design parameters of a camera + fan-laser sensor. The laser sits beside the
// camera (above it for stripes across the image, to its left for stripes down
// it), its X axis parallel to the image rows (or columns), and its middle
// plane crosses the optical axis where a stripe's image moves equally far
// either way over the working range.
struct SensorDesign {
  int image_width = 2590;             // px
  int image_height = 1942;            // px
  double pixel_pitch_um = 2.2;        // µm
  double focal_length_mm = 16.0;      // mm
  int line_count = 5;                 // laser planes
  double line_spacing_deg = 0.0;      // angle between adjacent planes; 0 = the widest that keeps all lines in view
  double baseline_mm = 0.0;           // camera centre to laser axis; 0 = the largest with unambiguous lines
  double working_distance_mm = 220.0; // nominal, along laser Z
  double working_half_range_mm = 48.0;
  double fan_angle_deg = 0.0;         // opening of each sheet along X; 0 = covers the image with margin
  StripeDirection direction = StripeDirection::kAcross;
  std::vector<double> distortion;     // lens distortion, OpenCV order k1 k2 p1 p2 [k3 …]; empty = none
  std::optional<LaserColour> laser_colour;  // written to the sensor file; unset = detected per frame

  // Throws monosl::Error naming the field and its allowed range.
  void Check() const;
};

// A sensor built from a design; the result passes Sensor::FromParts.
Sensor DesignSensor(const SensorDesign& design);

// Built-in sensors: "thesis" (the thesis's five-line gap & flush module,
// 2590×1942, 2.2 µm, 16 mm, 220 ± 48 mm, a 40 mm baseline) and "slip"
// (single line, 1280×960, 8 mm, 300–1000 mm, thesis chapter 4).
std::vector<std::string> BuiltinSensorNames();
bool IsBuiltinSensor(const std::string& name);
Sensor BuiltinSensor(const std::string& name);
SensorDesign BuiltinDesign(const std::string& name);

}  // namespace monosl
