#pragma once

#include <opencv2/core.hpp>

#include "monosl/stripe/stripe_types.h"

namespace monosl::stripe {

// The single-channel 8- or 16-bit image the extractor works on: the laser
// channel, minus the laser-off image when there is one (thesis 2.3.2),
// transposed for stripes that run down the image so the work is always per column.
struct PreparedImage {
  cv::Mat signal;       // CV_8UC1 or CV_16UC1
  bool transposed = false;
  int max_value = 255;  // saturation level of the input
};

// Throws monosl::Error for empty images, unsupported types and a background
// that does not match the image.
PreparedImage PrepareImage(const cv::Mat& image, const cv::Mat& background, Channel channel, bool transpose);

}  // namespace monosl::stripe
