#include "monosl/stripe/statistics.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

namespace monosl::stripe {
namespace {

// The definition the histogram answers: the smallest sample value with at
// least a share q of the sample at or below it.
double SortedQuantile(std::vector<int> sample, double q) {
  std::sort(sample.begin(), sample.end());
  const double target = q * sample.size();
  for (size_t k = 0; k < sample.size(); ++k) {
    if (k + 1 >= target) return sample[k];
  }
  return 0.0;
}

TEST(ValueHistogram, QuantilesMatchTheSortedSampleForEightAndSixteenBits) {
  std::mt19937 random(5);
  for (const int max_value : {255, 65535}) {
    for (const int size : {1, 2, 7, 300, 20000}) {
      // Values crowded near one level, as pixel values are, with a few far out.
      std::normal_distribution<double> level(0.3 * max_value, 0.01 * max_value + 2);
      std::uniform_int_distribution<int> anywhere(0, max_value);
      ValueHistogram histogram(max_value);
      std::vector<int> sample;
      for (int i = 0; i < size; ++i) {
        const int v = i % 10 == 0 ? anywhere(random) : std::clamp(static_cast<int>(std::lround(level(random))), 0, max_value);
        histogram.Add(v);
        sample.push_back(v);
      }
      ASSERT_EQ(histogram.total(), sample.size());
      for (const double q : {0.0, 0.001, 0.25, 0.5, 0.75, 0.999, 0.9995, 1.0}) {
        EXPECT_EQ(histogram.Quantile(q), SortedQuantile(sample, q)) << "max " << max_value << ", " << size << " values, q " << q;
      }
    }
  }
}

TEST(ValueHistogram, EmptyAndExtremeValues) {
  ValueHistogram empty(65535);
  EXPECT_EQ(empty.Quantile(0.5), 0.0);
  ValueHistogram ends(65535);
  ends.Add(0);
  ends.Add(65535);
  EXPECT_EQ(ends.Quantile(0.0), 0.0);
  EXPECT_EQ(ends.Quantile(0.5), 0.0);
  EXPECT_EQ(ends.Quantile(0.51), 65535.0);
  EXPECT_EQ(ends.Quantile(1.0), 65535.0);
}

}  // namespace
}  // namespace monosl::stripe
