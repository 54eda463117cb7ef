#include "monosl/core/statistics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace monosl {

double Median(std::vector<double> values) {
  if (values.empty()) return std::numeric_limits<double>::quiet_NaN();
  const size_t half = values.size() / 2;
  std::nth_element(values.begin(), values.begin() + half, values.end());
  const double upper = values[half];
  if (values.size() % 2) return upper;
  return 0.5 * (upper + *std::max_element(values.begin(), values.begin() + half));
}

double Mean(const std::vector<double>& values) {
  if (values.empty()) return std::numeric_limits<double>::quiet_NaN();
  return std::accumulate(values.begin(), values.end(), 0.0) / static_cast<double>(values.size());
}

double StandardDeviation(const std::vector<double>& values) {
  if (values.size() < 2) return 0.0;
  const double mean = Mean(values);
  double sum2 = 0.0;
  for (double v : values) sum2 += (v - mean) * (v - mean);
  return std::sqrt(sum2 / static_cast<double>(values.size() - 1));
}

double RobustSigma(const std::vector<double>& values) {
  const double median = Median(values);
  std::vector<double> deviations;
  deviations.reserve(values.size());
  for (double v : values) deviations.push_back(std::abs(v - median));
  return kMadToSigma * Median(std::move(deviations));
}

double RobustSigmaAboutZero(const std::vector<double>& residuals) {
  std::vector<double> magnitudes;
  magnitudes.reserve(residuals.size());
  for (double r : residuals) magnitudes.push_back(std::abs(r));
  return kMadToSigma * Median(std::move(magnitudes));
}

template <typename T>
double Percentile(std::vector<T> values, double fraction) {
  if (values.empty()) return std::numeric_limits<double>::quiet_NaN();
  // The small margin keeps fractions such as 0.98 · 50 from flooring one rank low.
  const double rank = std::clamp(fraction, 0.0, 1.0) * static_cast<double>(values.size()) + 1e-9;
  const auto at = values.begin() + std::min(values.size() - 1, static_cast<size_t>(rank));
  std::nth_element(values.begin(), at, values.end());
  return static_cast<double>(*at);
}

template double Percentile(std::vector<double> values, double fraction);
template double Percentile(std::vector<float> values, double fraction);

}  // namespace monosl
