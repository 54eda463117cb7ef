#include "monosl/stripe/statistics.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace monosl::stripe {
namespace {

constexpr double kClippedBackground = 1.0;  // a median this low is the floor of a signal clipped at 0

template <typename T>
FrameLevels Measure(const cv::Mat& signal, const cv::Rect& region, double bright_fraction, bool clipped) {
  const int max_value = sizeof(T) == 1 ? 255 : 65535;
  ValueHistogram values(max_value), differences(max_value);
  // About 150 000 samples whatever the size; rows every `step`, pairs of neighbours every `step` columns.
  const double area = static_cast<double>(region.area());
  const int step = std::max(1, static_cast<int>(std::sqrt(area / 150000.0)));
  for (int y = region.y; y < region.y + region.height; y += step) {
    const T* row = signal.ptr<T>(y);
    for (int x = region.x; x + 1 < region.x + region.width; x += step) {
      values.Add(row[x]);
      differences.Add(std::abs(static_cast<int>(row[x + 1]) - static_cast<int>(row[x])));
    }
  }
  FrameLevels out;
  if (values.total() == 0) return out;
  out.background = values.Quantile(0.5);
  out.peak = values.Quantile(0.9995);
  out.bright_level = values.Quantile(1.0 - bright_fraction);
  // |a − b| of two pixels with noise σ has median 0.954 σ (half-normal of σ√2).
  const double median_difference = differences.Quantile(0.5);
  out.noise = std::max(0.5, median_difference / 0.954);
  // A signal clipped at 0 holds zeros where its noise went negative, and most
  // neighbours' differences vanish: where its median is at the floor, the
  // upper quartile is 0.674 σ of the half that stayed.
  if (clipped && out.background <= kClippedBackground) out.noise = std::max(out.noise, values.Quantile(0.75) / 0.674);
  return out;
}

}  // namespace

double ValueHistogram::Quantile(double q) const {
  const double target = q * total_;
  double running = 0;
  for (size_t v = 0; v < counts_.size(); ++v) {
    running += counts_[v];
    if (running >= target && running > 0) return static_cast<double>(v);
  }
  return 0.0;
}

FrameLevels MeasureLevels(const cv::Mat& signal, const cv::Rect& region, double bright_fraction, bool clipped) {
  return signal.depth() == CV_8U ? Measure<uint8_t>(signal, region, bright_fraction, clipped)
                                 : Measure<uint16_t>(signal, region, bright_fraction, clipped);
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
