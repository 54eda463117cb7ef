#include "monosl/station/control_chart.h"

#include <cmath>
#include <numeric>

namespace monosl::station {
namespace {

constexpr double kD2 = 1.128;  // E[range] / σ for ranges of 2 consecutive points
constexpr int kRunLength = 7;

// +1 above the centre line beyond `sigmas` σ, −1 below it, 0 within.
int Zone(double value, double centre, double sigma, double sigmas) {
  if (value > centre + sigmas * sigma) return 1;
  if (value < centre - sigmas * sigma) return -1;
  return 0;
}

// Whether at least `needed` of the `window` points ending at `i` are beyond `sigmas` σ on `side`.
bool CountBeyond(const std::vector<double>& v, int i, int window, int needed, double centre, double sigma, double sigmas, int side) {
  if (i + 1 < window) return false;
  int count = 0;
  for (int k = i - window + 1; k <= i; ++k) count += Zone(v[k], centre, sigma, sigmas) == side;
  return count >= needed;
}

}  // namespace

const char* ToString(ControlRule rule) {
  switch (rule) {
    case ControlRule::kBeyondThreeSigma: return "beyond_3_sigma";
    case ControlRule::kTwoOfThreeBeyondTwo: return "2_of_3_beyond_2_sigma";
    case ControlRule::kFourOfFiveBeyondOne: return "4_of_5_beyond_1_sigma";
    case ControlRule::kRunOfSeven: return "7_on_one_side";
    case ControlRule::kTrendOfSeven: return "7_trending";
  }
  return "?";
}

ControlChart IndividualsChart(std::vector<double> values, double nominal, double tolerance) {
  ControlChart c;
  c.values = std::move(values);
  c.capability = ComputeCapability(c.values, nominal, tolerance);
  const int n = static_cast<int>(c.values.size());
  if (n == 0) return c;
  c.centre = c.capability.mean;
  if (n < 2) return c;
  double moving_range = 0;
  for (int i = 1; i < n; ++i) moving_range += std::abs(c.values[i] - c.values[i - 1]);
  const double sigma = moving_range / (n - 1) / kD2;
  if (!(sigma > 0)) return c;
  c.sigma = sigma;
  c.lower_limit = c.centre - 3 * sigma;
  c.upper_limit = c.centre + 3 * sigma;
  const std::vector<double>& v = c.values;
  for (int i = 0; i < n; ++i) {
    auto add = [&](ControlRule rule, int side) { c.breaks.push_back({rule, i, side > 0 ? "high" : "low"}); };
    for (int side : {1, -1}) {
      if (Zone(v[i], c.centre, sigma, 3) == side) add(ControlRule::kBeyondThreeSigma, side);
      // The zone rules count only when the newest point is itself in the zone (else the break was already reported).
      if (Zone(v[i], c.centre, sigma, 2) == side && CountBeyond(v, i, 3, 2, c.centre, sigma, 2, side)) add(ControlRule::kTwoOfThreeBeyondTwo, side);
      if (Zone(v[i], c.centre, sigma, 1) == side && CountBeyond(v, i, 5, 4, c.centre, sigma, 1, side)) add(ControlRule::kFourOfFiveBeyondOne, side);
      if (CountBeyond(v, i, kRunLength, kRunLength, c.centre, sigma, 0, side)) add(ControlRule::kRunOfSeven, side);
      if (i + 1 >= kRunLength) {
        bool trend = true;
        for (int k = i - kRunLength + 2; k <= i && trend; ++k) trend = side > 0 ? v[k] > v[k - 1] : v[k] < v[k - 1];
        if (trend) add(ControlRule::kTrendOfSeven, side);
      }
    }
  }
  return c;
}

}  // namespace monosl::station
