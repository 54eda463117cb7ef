#pragma once

#include <any>
#include <memory>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "monosl/acquire/frame.h"
#include "monosl/core/sensor.h"
#include "monosl/station/station_config.h"

namespace monosl::station {

// One result of a module: what the command line's --json prints for it.
struct Measurement {
  nlohmann::json result;        // docs/formats.md: the gapflush, surface or slip object
  bool target_in_range = true;  // false: no target in front of the sensor (for trigger range)
  cv::Mat overlay;              // the frame with what was found drawn on it (8-bit BGR)
  std::any raw;                 // the measuring module's own result, for Combine
};

// Measures frames for one module with its kind's gauge.
class Measurer {
 public:
  virtual ~Measurer() = default;
  virtual Measurement Measure(const acquire::Frame& frame) = 0;
  // Several frames of one point as one result (their measurements, in order).
  virtual Measurement Combine(const std::vector<acquire::Frame>& frames, const std::vector<Measurement>& parts) = 0;
  // The source started again from its first frame (slip: a new reference).
  virtual void Restart() {}
  // The result's numeric values that tolerances, charts and the CSV use.
  virtual std::vector<std::string> ValueNames() const = 0;
};

// Throws monosl::Error for a sensor that cannot do the module's measurement
// (slip with a multi-line sensor) or options out of range.
std::unique_ptr<Measurer> MakeMeasurer(const ModuleConfig& config, const Sensor& sensor);
std::unique_ptr<Measurer> MakeGapFlushMeasurer(const ModuleConfig& config, const Sensor& sensor);
std::unique_ptr<Measurer> MakeSurfaceMeasurer(const ModuleConfig& config, const Sensor& sensor);
std::unique_ptr<Measurer> MakeSlipMeasurer(const ModuleConfig& config, const Sensor& sensor);

// An overlay no wider than `max_width`, for storing and showing on a page
// (800 px: a module panel on a wide screen at twice the pixel density).
cv::Mat ShrinkForPage(const cv::Mat& overlay, int max_width = 800);

}  // namespace monosl::station
