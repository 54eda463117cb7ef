#pragma once

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <vector>

#include "monosl/circles/circle.h"

namespace monosl::io {

// {"circles": [{"x", "y", "r", "score", "complete"}, …]} (docs/formats.md).
nlohmann::json CirclesToJson(const std::vector<circles::Circle>& found);

// Each circle's rim and centre, with its rank.
void DrawCircles(cv::Mat* canvas, const std::vector<circles::Circle>& found, const cv::Scalar& colour = cv::Scalar(0, 0, 255));

}  // namespace monosl::io
