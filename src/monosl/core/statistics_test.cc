#include "monosl/core/statistics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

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

TEST(Statistics, RobustSigmaAboutZeroTakesMagnitudes) {
  // Magnitudes 1 1 2 3 50 → median 2, whatever the signs.
  EXPECT_NEAR(RobustSigmaAboutZero({-1, 1, 2, -3, 50}), 2.0 * kMadToSigma, 1e-12);
  EXPECT_TRUE(std::isnan(RobustSigmaAboutZero({})));
  // Of many normal residuals it estimates their σ.
  std::mt19937 random(5);
  std::normal_distribution<double> noise(0.0, 0.3);
  std::vector<double> normal;
  for (int i = 0; i < 20000; ++i) normal.push_back(noise(random));
  EXPECT_NEAR(RobustSigmaAboutZero(normal), 0.3, 0.01);
}

TEST(Statistics, PercentileIsTheNearestRankBelow) {
  const std::vector<double> ten = {9, 0, 8, 1, 7, 2, 6, 3, 5, 4};
  EXPECT_EQ(Percentile(ten, 0.0), 0.0);
  EXPECT_EQ(Percentile(ten, 0.5), 5.0);    // floor(0.5 · 10) = 5 values below
  EXPECT_EQ(Percentile(ten, 0.95), 9.0);
  EXPECT_EQ(Percentile(ten, 1.0), 9.0);
  EXPECT_EQ(Percentile(ten, 0.29), 2.0);
  // 0.98 · 50 is 49 in exact arithmetic: the rank must not floor to 48.
  std::vector<float> fifty;
  for (int i = 0; i < 50; ++i) fifty.push_back(static_cast<float>(49 - i));
  EXPECT_EQ(Percentile(fifty, 0.98), 49.0);
  EXPECT_EQ(Percentile(fifty, 0.02), 1.0);
  EXPECT_TRUE(std::isnan(Percentile(std::vector<double>{}, 0.5)));
}

}  // namespace
}  // namespace monosl
