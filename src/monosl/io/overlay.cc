#include "monosl/io/overlay.h"

#include <opencv2/imgproc.hpp>

namespace monosl::io {

cv::Mat OverlayCanvas(const cv::Mat& image) {
  cv::Mat grey = image;
  if (image.channels() == 4) cv::cvtColor(image, grey, cv::COLOR_BGRA2BGR);
  cv::Mat eight;
  if (grey.depth() != CV_8U) {
    double max_value;
    cv::minMaxLoc(grey.reshape(1), nullptr, &max_value);
    grey.convertTo(eight, CV_8U, max_value > 0 ? 255.0 / max_value : 1.0);
  } else {
    eight = grey;
  }
  cv::Mat out;
  if (eight.channels() == 1) {
    cv::cvtColor(eight, out, cv::COLOR_GRAY2BGR);
  } else {
    out = eight.clone();
  }
  // Dark images (black paint) are brightened so the drawing's context shows.
  const double mean = cv::mean(out)[0];
  if (mean < 40.0) out.convertTo(out, -1, 2.0, 20.0);
  return out;
}

}  // namespace monosl::io
