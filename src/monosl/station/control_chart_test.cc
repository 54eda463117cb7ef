#include "monosl/station/control_chart.h"

#include <gtest/gtest.h>

#include <algorithm>

namespace monosl::station {
namespace {

// Alternating ±0.02 about 4.0: MR̄ = 0.04, σ = 0.04 / 1.128.
std::vector<double> Stable(int n) {
  std::vector<double> v;
  for (int i = 0; i < n; ++i) v.push_back(4.0 + (i % 2 ? 0.02 : -0.02));
  return v;
}

bool BrokenAt(const ControlChart& c, ControlRule rule, int index, const std::string& side) {
  return std::any_of(c.breaks.begin(), c.breaks.end(), [&](const RuleBreak& b) { return b.rule == rule && b.index == index && b.side == side; });
}

TEST(ControlChart, LimitsFromTheMeanMovingRange) {
  const ControlChart c = IndividualsChart(Stable(20), 4.0, 0.3);
  EXPECT_NEAR(c.centre, 4.0, 1e-12);
  ASSERT_TRUE(c.sigma);
  EXPECT_NEAR(*c.sigma, 0.04 / 1.128, 1e-12);
  EXPECT_NEAR(*c.upper_limit, 4.0 + 3 * 0.04 / 1.128, 1e-12);
  EXPECT_NEAR(*c.lower_limit, 4.0 - 3 * 0.04 / 1.128, 1e-12);
  ASSERT_TRUE(c.capability.cp);
  EXPECT_TRUE(c.breaks.empty()) << ToString(c.breaks.front().rule);
}

TEST(ControlChart, SevenInARowAboveTheCentreIsFlaggedWhileEveryPartStillPasses) {
  // A slow drift upward, each part well inside 4.0 ± 0.3: the run rule fires at its seventh point.
  std::vector<double> v = Stable(21);  // ends below the centre
  for (int i = 0; i < 7; ++i) v.push_back(4.05 + 0.001 * (i % 2));
  const ControlChart c = IndividualsChart(v, 4.0, 0.3);
  EXPECT_TRUE(std::all_of(v.begin(), v.end(), [](double x) { return std::abs(x - 4.0) <= 0.3; }));
  EXPECT_TRUE(BrokenAt(c, ControlRule::kRunOfSeven, 27, "high"));
  EXPECT_FALSE(BrokenAt(c, ControlRule::kRunOfSeven, 26, "high")) << "six in a row is not yet a run";
}

TEST(ControlChart, SevenRisingPointsAreATrend) {
  std::vector<double> v = Stable(12);
  for (int i = 0; i < 7; ++i) v.push_back(3.96 + 0.01 * i);
  const ControlChart c = IndividualsChart(v, 4.0, 0.3);
  EXPECT_TRUE(BrokenAt(c, ControlRule::kTrendOfSeven, 18, "high"));
  EXPECT_FALSE(BrokenAt(c, ControlRule::kTrendOfSeven, 17, "high"));
}

TEST(ControlChart, TheZoneRules) {
  const double sigma = 0.04 / 1.128;
  std::vector<double> beyond = Stable(20);
  beyond.push_back(4.0 + 4 * sigma);
  EXPECT_TRUE(BrokenAt(IndividualsChart(beyond, 4, 0.3), ControlRule::kBeyondThreeSigma, 20, "high"));

  // Two of three beyond 2σ below (the mean and σ shift a little with the points added; 2.6σ stays beyond 2σ).
  std::vector<double> two = Stable(30);
  two.push_back(4.0 - 2.6 * sigma);
  two.push_back(4.0);
  two.push_back(4.0 - 2.6 * sigma);
  const ControlChart c2 = IndividualsChart(two, 4, 0.3);
  EXPECT_TRUE(BrokenAt(c2, ControlRule::kTwoOfThreeBeyondTwo, 32, "low"));
  EXPECT_FALSE(BrokenAt(c2, ControlRule::kBeyondThreeSigma, 32, "low"));

  std::vector<double> four = Stable(30);
  for (double k : {1.6, 1.6, 0.0, 1.6, 1.6}) four.push_back(4.0 + k * sigma);
  EXPECT_TRUE(BrokenAt(IndividualsChart(four, 4, 0.3), ControlRule::kFourOfFiveBeyondOne, 34, "high"));
}

TEST(ControlChart, NoLimitsWithoutSpread) {
  const ControlChart c = IndividualsChart({4.0, 4.0, 4.0}, 4.0, 0.3);
  EXPECT_FALSE(c.sigma);
  EXPECT_TRUE(c.breaks.empty());
  EXPECT_FALSE(IndividualsChart({}, 4, 0.3).sigma);
}

}  // namespace
}  // namespace monosl::station
