#include "monosl/core/statistics.h"

#include <gtest/gtest.h>

#include <cmath>

namespace monosl {
namespace {

TEST(Statistics, MedianOfOddEvenAndNoValues) {
  EXPECT_DOUBLE_EQ(Median({3, 1, 2}), 2.0);
  EXPECT_DOUBLE_EQ(Median({4, 1, 3, 2}), 2.5);
  EXPECT_DOUBLE_EQ(Median({7}), 7.0);
  EXPECT_TRUE(std::isnan(Median({})));
}

TEST(Statistics, MeanAndStandardDeviation) {
  EXPECT_DOUBLE_EQ(Mean({1, 2, 3, 6}), 3.0);
  EXPECT_TRUE(std::isnan(Mean({})));
  // Sample standard deviation of 2, 4, 4, 4, 5, 5, 7, 9: sqrt(32 / 7).
  EXPECT_NEAR(StandardDeviation({2, 4, 4, 4, 5, 5, 7, 9}), std::sqrt(32.0 / 7.0), 1e-12);
  EXPECT_EQ(StandardDeviation({5}), 0.0);
}

TEST(Statistics, RobustSigmaIgnoresOutliers) {
  // Median 3, absolute deviations 2 1 0 1 97 → MAD 1.
  EXPECT_NEAR(RobustSigma({1, 2, 3, 4, 100}), 1.4826, 1e-12);
}

}  // namespace
}  // namespace monosl
