#pragma once

#include <nlohmann/json.hpp>

#include "monosl/core/sensor_report.h"

namespace monosl::io {

// `monosl sensor show --json`: what a sensor file describes, with its
// derived baseline, triangulation angle, resolutions and field of view.
nlohmann::json SensorReportToJson(const SensorReport& report);

}  // namespace monosl::io
