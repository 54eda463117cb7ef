#pragma once

#include <opencv2/core.hpp>
#include <optional>
#include <vector>

#include "monosl/circles/circle.h"

namespace monosl::circles {

// Sub-pixel centre and radius: along rays from the centre, the strongest
// edge within a band about the rim (the gradient peak, interpolated), then
// a least-squares circle through those points with far ones dropped;
// twice, re-casting the rays. Sets `score` (share of the rays whose edge
// lies on the circle with the dominant polarity), `longest_arc`, `support`
// and `axis_ratio` (of the ellipse through the supporting edge points). `grey` is CV_32F. Empty when the fit wanders off, or when
// fewer than `early_reject` of the first rays find an edge near the start.
std::optional<Circle> RefineOnRadialEdges(const cv::Mat& grey, const Circle& start, double early_reject = 0.0);

// How many rays the refinement casts about a circle of this radius (one per 2 px of rim, 24…720).
int RimRayCount(double radius);

// For each of `sectors` equal stretches of the rim, the share of its rays
// whose edge lies on the circle square-on (no fitting: the circle as given).
std::vector<double> RimSupportBySector(const cv::Mat& grey, const Circle& circle, int sectors);

}  // namespace monosl::circles
