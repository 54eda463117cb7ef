#include "monosl/core/dark_regions.h"

#include <opencv2/imgproc.hpp>

namespace monosl {

cv::Mat DarkMask(const cv::Mat& grey_float, double blur_sigma_px) {
  double low, high;
  cv::minMaxLoc(grey_float, &low, &high);
  const double scale = high > low ? 255.0 / (high - low) : 1.0;
  cv::Mat eight;
  grey_float.convertTo(eight, CV_8U, scale, -low * scale);
  if (blur_sigma_px > 0.0) cv::GaussianBlur(eight, eight, cv::Size(0, 0), blur_sigma_px);
  cv::Mat dark;
  cv::threshold(eight, dark, 0, 255, cv::THRESH_BINARY_INV | cv::THRESH_OTSU);
  return dark;
}

std::vector<std::vector<cv::Point>> RegionContours(const cv::Mat& mask, double min_area, bool outer_only) {
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(mask, contours, outer_only ? cv::RETR_EXTERNAL : cv::RETR_LIST, cv::CHAIN_APPROX_SIMPLE);
  std::vector<std::vector<cv::Point>> kept;
  for (auto& contour : contours) {
    if (cv::contourArea(contour) >= min_area) kept.push_back(std::move(contour));
  }
  return kept;
}

}  // namespace monosl
