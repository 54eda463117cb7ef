#pragma once

#include <opencv2/core.hpp>

namespace monosl::stripe {

// Two exposures of the same view fused into one frame with the range of
// both: each value from the longer exposure where it does not clip, else
// from the shorter one scaled by the exposure ratio. The result is 16-bit
// with the short exposure's full scale at 65535 (a long value v of an 8-bit
// pair is v · 257 / ratio); it clips only where the short exposure clips.
// Fuse a pair's laser-off frames the same way.
//
// `ratio`: the long exposure's time over the short one's, > 1. Throws
// monosl::Error when the frames are empty, of other sizes, types or channel
// counts, not 8- or 16-bit, or the ratio is not above 1 (or not finite).
cv::Mat FuseExposures(const cv::Mat& short_exposure, const cv::Mat& long_exposure, double ratio);

}  // namespace monosl::stripe
