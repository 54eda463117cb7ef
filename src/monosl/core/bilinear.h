#pragma once

#include <cmath>
#include <opencv2/core.hpp>

namespace monosl {

// Bilinear samples of images, the one interpolation the measuring code uses
// between pixels.

// Every channel of a C-channel image of T (uint8_t or float) at (x, y), into
// out[0…C−1]. The caller keeps (x, y) within [0, cols − 1) × [0, rows − 1):
// no bounds are checked, for the inner loops of ray casting.
template <typename T, int C>
inline void SampleChannels(const cv::Mat& image, double x, double y, float* out) {
  const int x0 = static_cast<int>(x), y0 = static_cast<int>(y);
  const float fx = static_cast<float>(x - x0), fy = static_cast<float>(y - y0);
  const T* row0 = image.ptr<T>(y0) + C * x0;
  const T* row1 = image.ptr<T>(y0 + 1) + C * x0;
  for (int c = 0; c < C; ++c) {
    const float top = (1 - fx) * static_cast<float>(row0[c]) + fx * static_cast<float>(row0[C + c]);
    const float bottom = (1 - fx) * static_cast<float>(row1[c]) + fx * static_cast<float>(row1[C + c]);
    out[c] = (1 - fy) * top + fy * bottom;
  }
}

// A CV_32F image at (x, y); NaN outside it.
inline double SampleBilinear(const cv::Mat& image_float, double x, double y) {
  const int x0 = static_cast<int>(std::floor(x)), y0 = static_cast<int>(std::floor(y));
  if (x0 < 0 || y0 < 0 || x0 + 1 >= image_float.cols || y0 + 1 >= image_float.rows) return NAN;
  const double fx = x - x0, fy = y - y0;
  const float* r0 = image_float.ptr<float>(y0);
  const float* r1 = image_float.ptr<float>(y0 + 1);
  return (1 - fy) * ((1 - fx) * r0[x0] + fx * r0[x0 + 1]) + fy * ((1 - fx) * r1[x0] + fx * r1[x0 + 1]);
}

}  // namespace monosl
