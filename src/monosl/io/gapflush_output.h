#pragma once

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <string>

#include "monosl/gapflush/gapflush_types.h"

namespace monosl::io {

// The measurement as JSON (docs/formats.md "monosl gapflush").
nlohmann::json GapFlushToJson(const gapflush::GapFlushResult& result);

// One line a person reads: "gap 4.203 mm  flush +0.702 mm  (sd …, 5 of 5 stripes, 220 mm away)  ok".
std::string GapFlushSummary(const gapflush::GapFlushResult& result);

// Stripes, edge points and values drawn on the image (thesis Fig. 2-17, 5-10).
void DrawGapFlush(cv::Mat* canvas, const gapflush::GapFlushResult& result);

}  // namespace monosl::io
