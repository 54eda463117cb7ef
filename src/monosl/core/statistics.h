#pragma once

#include <vector>

namespace monosl {

// The median: NaN for no values, the mean of the two middle values for an even count.
double Median(std::vector<double> values);

// The arithmetic mean; NaN for no values.
double Mean(const std::vector<double>& values);

// The sample standard deviation (n − 1 in the denominator); 0 for fewer than two values.
double StandardDeviation(const std::vector<double>& values);

// A robust σ of the values' spread about their median: 1.4826 × the median
// absolute deviation (the σ of normally distributed values); NaN for none.
double RobustSigma(const std::vector<double>& values);

}  // namespace monosl
