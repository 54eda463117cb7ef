#pragma once

#include <string>
#include <vector>

#include "monosl/core/sensor.h"

namespace monosl {

// Reads a sensor file (docs/formats.md, "The sensor file": OpenCV FileStorage YAML
// or JSON). A camera file written by OpenCV's own calibration tools loads as
// the camera part. Throws monosl::Error with a message that names the file,
// the key and the problem (a key the format does not have too, docs/formats.md);
// recoverable oddities go to `warnings`. JSON or YAML is told by the content.
Sensor LoadSensor(const std::string& path, std::vector<std::string>* warnings = nullptr);
// Reads only the camera part (image size, camera_matrix, distortion_coefficients).
PinholeCamera LoadCamera(const std::string& path);

// Writes the sensor in the same format (".json" path → JSON, otherwise YAML).
void SaveSensor(const Sensor& sensor, const std::string& path);

}  // namespace monosl
