#pragma once

#include <opencv2/core.hpp>
#include <vector>

namespace monosl {

// The dark regions of an image of dark marks on a light surface: the grey
// levels stretched to their range, smoothed by a Gaussian of `blur_sigma_px`,
// split by Otsu's threshold. CV_8U, 255 where dark.
cv::Mat DarkMask(const cv::Mat& grey_float, double blur_sigma_px);

// The outer contours of a mask's regions of at least `min_area` pixels.
std::vector<std::vector<cv::Point>> RegionContours(const cv::Mat& mask, double min_area, bool outer_only);

}  // namespace monosl
