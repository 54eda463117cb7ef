#pragma once

#include <optional>
#include <vector>

namespace monosl::station {

// Process capability of a value against nominal ± tolerance: Cp = (USL − LSL) / 6σ,
// Cpk = min(USL − μ, μ − LSL) / 3σ, σ the sample standard deviation.
struct Capability {
  int count = 0;
  double mean = 0.0;
  double sd = 0.0;
  std::optional<double> cp, cpk;  // unset with fewer than 2 values or no spread
};

Capability ComputeCapability(const std::vector<double>& values, double nominal, double tolerance);

}  // namespace monosl::station
