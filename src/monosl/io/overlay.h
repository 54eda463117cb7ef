#pragma once

#include <opencv2/core.hpp>
#include <string>

namespace monosl::io {

// An 8-bit BGR copy of any image, stretched so its contents are visible, to draw on.
cv::Mat OverlayCanvas(const cv::Mat& image);

}  // namespace monosl::io
