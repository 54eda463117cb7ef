#pragma once

#include <vector>

namespace monosl {

// σ of normally distributed values per unit of their median absolute deviation.
inline constexpr double kMadToSigma = 1.4826;

// The median: NaN for no values, the mean of the two middle values for an even count.
double Median(std::vector<double> values);

// The arithmetic mean; NaN for no values.
double Mean(const std::vector<double>& values);

// The sample standard deviation (n − 1 in the denominator); 0 for fewer than two values.
double StandardDeviation(const std::vector<double>& values);

// A robust σ of the values' spread about their median: 1.4826 × the median
// absolute deviation (the σ of normally distributed values); NaN for none.
double RobustSigma(const std::vector<double>& values);

// A robust σ of residuals that centre on zero (distances from a fitted model):
// 1.4826 × the median of their magnitudes; NaN for none.
double RobustSigmaAboutZero(const std::vector<double>& residuals);

// The value with floor(fraction · n) of the n values below it (no
// interpolation; fraction in [0, 1], the largest value for 1); NaN for none.
// The element type may be float for large samples of pixel values.
template <typename T>
double Percentile(std::vector<T> values, double fraction);

extern template double Percentile(std::vector<double> values, double fraction);
extern template double Percentile(std::vector<float> values, double fraction);

}  // namespace monosl
