#pragma once

#include <opencv2/core.hpp>

namespace monosl {

// An 8- or 16-bit, mono or colour (BGR, BGRA) image as single-channel float grey levels.
cv::Mat GreyFloat(const cv::Mat& image);

// The same as 8-bit grey levels; deeper images are scaled so that their
// brightest pixel is 255 (the OpenCV detectors take 8 bits).
cv::Mat Grey8(const cv::Mat& image);

}  // namespace monosl
