#include "monosl/stripe/statistics.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace monosl::stripe {
namespace {

// Value below which a share q of a histogram's counts lie.
double Quantile(const std::vector<int>& histogram, size_t total, double q) {
  const double target = q * total;
  double running = 0;
  for (size_t v = 0; v < histogram.size(); ++v) {
    running += histogram[v];
    if (running >= target) return static_cast<double>(v);
  }
  return static_cast<double>(histogram.size() - 1);
}

template <typename T>
FrameLevels Measure(const cv::Mat& signal, const cv::Rect& region, double bright_fraction) {
  const int levels = sizeof(T) == 1 ? 256 : 65536;
  std::vector<int> values(levels, 0), differences(levels, 0);
  // About 150 000 samples whatever the size; rows every `step`, pairs of neighbours every `step` columns.
  const double area = static_cast<double>(region.area());
  const int step = std::max(1, static_cast<int>(std::sqrt(area / 150000.0)));
  size_t count = 0, pairs = 0;
  for (int y = region.y; y < region.y + region.height; y += step) {
    const T* row = signal.ptr<T>(y);
    for (int x = region.x; x + 1 < region.x + region.width; x += step) {
      ++values[row[x]];
      ++count;
      ++differences[std::abs(static_cast<int>(row[x + 1]) - static_cast<int>(row[x]))];
      ++pairs;
    }
  }
  FrameLevels out;
  if (count == 0) return out;
  out.background = Quantile(values, count, 0.5);
  out.peak = Quantile(values, count, 0.9995);
  out.bright_level = Quantile(values, count, 1.0 - bright_fraction);
  // |a − b| of two pixels with noise σ has median 0.954 σ (half-normal of σ√2).
  const double median_difference = Quantile(differences, pairs, 0.5);
  out.noise = std::max(0.5, median_difference / 0.954);
  return out;
}

}  // namespace

FrameLevels MeasureLevels(const cv::Mat& signal, const cv::Rect& region, double bright_fraction) {
  return signal.depth() == CV_8U ? Measure<uint8_t>(signal, region, bright_fraction)
                                 : Measure<uint16_t>(signal, region, bright_fraction);
}

double ChooseThreshold(const FrameLevels& levels, const StripeOptions& options) {
  double threshold;
  if (options.threshold_rule == ThresholdRule::kThesis) {
    threshold = levels.bright_level;
  } else {
    const double contrast = std::max(0.0, levels.peak - levels.background);
    threshold = levels.background + std::max(options.noise_factor * levels.noise, options.contrast_fraction * contrast);
  }
  return std::max(threshold, levels.background + 1.0);
}

}  // namespace monosl::stripe
