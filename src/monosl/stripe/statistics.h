#pragma once

#include <opencv2/core.hpp>

#include <cstddef>
#include <vector>

#include "monosl/stripe/stripe_types.h"

namespace monosl::stripe {

// Counts of the integer values 0…max_value of a sample: its quantiles in
// linear time, for samples of pixel values and their differences.
class ValueHistogram {
 public:
  explicit ValueHistogram(int max_value) : counts_(static_cast<size_t>(max_value) + 1, 0) {}
  void Add(int value) {
    ++counts_[value];
    ++total_;
  }
  size_t total() const { return total_; }
  // The smallest value at or below which a share q of the sample lies; 0 for an empty sample.
  double Quantile(double q) const;

 private:
  std::vector<int> counts_;
  size_t total_ = 0;
};

// Levels of a frame from a sparse sample (every few rows and columns).
struct FrameLevels {
  double background = 0;  // median
  double noise = 1;       // pixel noise σ, from neighbouring-pixel differences (ignores smooth structure)
  double peak = 0;        // a high percentile: the level of the stripes' cores
  double bright_level = 0;  // the level above which `bright_fraction` of the sample lies (thesis rule)
};

// `clipped`: the signal is a difference clipped at 0 (a colour's excess over
// the others), whose noise shows only where it stayed positive.
FrameLevels MeasureLevels(const cv::Mat& signal, const cv::Rect& region, double bright_fraction, bool clipped = false);

// The detection threshold (thesis 5.3.2, or the adaptive rule), at least one level above the background.
double ChooseThreshold(const FrameLevels& levels, const StripeOptions& options);

}  // namespace monosl::stripe
