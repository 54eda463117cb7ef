#include "monosl/core/grey_image.h"

#include <opencv2/imgproc.hpp>

namespace monosl {
namespace {

cv::Mat OneChannel(const cv::Mat& image) {
  cv::Mat grey = image;
  if (image.channels() == 3) cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
  if (image.channels() == 4) cv::cvtColor(image, grey, cv::COLOR_BGRA2GRAY);
  return grey;
}

}  // namespace

cv::Mat GreyFloat(const cv::Mat& image) {
  cv::Mat f;
  OneChannel(image).convertTo(f, CV_32F);
  return f;
}

cv::Mat Grey8(const cv::Mat& image) {
  cv::Mat grey = OneChannel(image);
  if (grey.depth() != CV_8U) {
    double max_value;
    cv::minMaxLoc(grey, nullptr, &max_value);
    grey.convertTo(grey, CV_8U, max_value > 0 ? 255.0 / max_value : 1.0);
  }
  return grey;
}

}  // namespace monosl
