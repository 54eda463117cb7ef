#include "monosl/testing/synthetic_stripes.h"

#include <algorithm>
#include <cmath>
#include <random>

namespace monosl::testing {

cv::Mat MakeSyntheticStripes(int width, int height, const std::vector<SyntheticLine>& lines, double background,
                             double noise_sigma, uint64_t seed, int depth) {
  cv::Mat clean(height, width, CV_64F, cv::Scalar(background));
  for (const SyntheticLine& line : lines) {
    const int reach = static_cast<int>(std::ceil(6.0 * line.sigma)) + 1;
    for (int x = 0; x < width; ++x) {
      const double coverage = std::clamp(x + 0.5 - line.x_start, 0.0, 1.0) * std::clamp(line.x_end - (x - 0.5), 0.0, 1.0);
      if (coverage <= 0.0) continue;
      const double centre = line.CentreAt(x);
      const int y0 = static_cast<int>(std::floor(centre)) - reach, y1 = static_cast<int>(std::ceil(centre)) + reach;
      for (int y = std::max(0, y0); y <= std::min(height - 1, y1); ++y) {
        const double d = (y - centre) / line.sigma;
        clean.at<double>(y, x) += coverage * line.amplitude * std::exp(-0.5 * d * d);
      }
    }
  }
  std::mt19937_64 random(seed);
  std::normal_distribution<double> noise(0.0, noise_sigma);
  const double max_value = depth == CV_8U ? 255.0 : 65535.0;
  cv::Mat out(height, width, depth);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      const double v = std::clamp(std::round(clean.at<double>(y, x) + noise(random)), 0.0, max_value);
      if (depth == CV_8U) {
        out.at<uint8_t>(y, x) = static_cast<uint8_t>(v);
      } else {
        out.at<uint16_t>(y, x) = static_cast<uint16_t>(v);
      }
    }
  }
  return out;
}

double CentreCramerRaoBound(double sigma, double snr) { return std::sqrt(2.0 * sigma / std::sqrt(M_PI)) / snr; }

}  // namespace monosl::testing
