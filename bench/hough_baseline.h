#pragma once

// OpenCV's HoughCircles as the circle benchmarks' baseline: the same grey
// conversion and blur CCDA uses, the circles in monosl's type.
#include <opencv2/imgproc.hpp>
#include <vector>

#include "monosl/circles/circle.h"

namespace monosl::bench {

struct HoughSettings {
  int method = cv::HOUGH_GRADIENT;
  double param1 = 100, param2 = 35;
  int min_radius = 6, max_radius = 70;
};

inline std::vector<circles::Circle> HoughCirclesOf(const cv::Mat& bgr, const HoughSettings& s) {
  cv::Mat grey;
  cv::cvtColor(bgr, grey, cv::COLOR_BGR2GRAY);
  cv::GaussianBlur(grey, grey, cv::Size(5, 5), 1.0);
  std::vector<cv::Vec3f> found;
  cv::HoughCircles(grey, found, s.method, s.method == cv::HOUGH_GRADIENT_ALT ? 1.5 : 1.0, 12, s.param1, s.param2, s.min_radius,
                   s.max_radius);
  std::vector<circles::Circle> out;
  for (const cv::Vec3f& c : found) {
    circles::Circle circle;
    circle.centre = Eigen::Vector2d(c[0], c[1]);
    circle.radius = c[2];
    out.push_back(circle);
  }
  return out;
}

}  // namespace monosl::bench
