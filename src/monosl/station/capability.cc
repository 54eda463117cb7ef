#include "monosl/station/capability.h"

#include <algorithm>

#include "monosl/core/statistics.h"

namespace monosl::station {

Capability ComputeCapability(const std::vector<double>& values, double nominal, double tolerance) {
  Capability c;
  c.count = static_cast<int>(values.size());
  if (values.empty()) return c;
  c.mean = Mean(values);
  if (values.size() < 2) return c;
  c.sd = StandardDeviation(values);
  if (!(c.sd > 0)) return c;
  const double upper = nominal + tolerance, lower = nominal - tolerance;
  c.cp = (upper - lower) / (6 * c.sd);
  c.cpk = std::min(upper - c.mean, c.mean - lower) / (3 * c.sd);
  return c;
}

}  // namespace monosl::station
