#pragma once

#include <opencv2/core.hpp>
#include <optional>

#include "monosl/circles/circle.h"

namespace monosl::circles {

// Sub-pixel centre and radius: along rays from the centre, the strongest
// edge within a band about the rim (the gradient peak, interpolated), then
// a least-squares circle through those points with far ones dropped;
// twice, re-casting the rays. Sets `score` (share of the rays whose edge
// lies on the circle with the dominant polarity), `longest_arc` and
// `support`. `grey` is CV_32F. Empty when the fit wanders off, or when
// fewer than `early_reject` of the first rays find an edge near the start.
std::optional<Circle> RefineOnRadialEdges(const cv::Mat& grey, const Circle& start, double early_reject = 0.0);

}  // namespace monosl::circles
