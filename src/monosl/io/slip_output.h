#pragma once

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <string>

#include "monosl/slip/face_pose.h"
#include "monosl/slip/features.h"
#include "monosl/slip/slip_tracker.h"

namespace monosl::io {

// One frame as a JSON object: frame, status, and — only when measured —
// slip_mm, increment_mm, rotation_deg, event and the rest (docs/formats.md).
nlohmann::json SlipReadingToJson(const slip::SlipReading& reading, const slip::FacePose& pose);
// One line of text for a person watching.
std::string SlipReadingSummary(const slip::SlipReading& reading);

// Draws the edge points, the fitted edges and laser line, the corners and the reference point.
void DrawSlipFeatures(cv::Mat* canvas, const slip::SlipFeatures& features, const slip::SlipReading& reading);

}  // namespace monosl::io
