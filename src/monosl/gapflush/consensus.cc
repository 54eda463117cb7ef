#include "monosl/gapflush/consensus.h"

#include <algorithm>
#include <cmath>

#include "monosl/core/statistics.h"

namespace monosl::gapflush {

Consensus Agree(const std::vector<double>& gaps, const std::vector<double>& flushes, double tolerance) {
  const size_t n = gaps.size();
  Consensus best;
  best.used.assign(n, false);
  double best_spread = 1e300;
  for (size_t i = 0; i < n; ++i) {
    std::vector<bool> used(n, false);
    std::vector<double> g, f;
    for (size_t j = 0; j < n; ++j) {
      if (std::abs(gaps[j] - gaps[i]) <= tolerance && std::abs(flushes[j] - flushes[i]) <= tolerance) {
        used[j] = true;
        g.push_back(gaps[j]);
        f.push_back(flushes[j]);
      }
    }
    const double spread = StandardDeviation(g) + StandardDeviation(f);
    const int count = static_cast<int>(g.size());
    if (count > best.agreeing || (count == best.agreeing && spread < best_spread)) {
      best.used = used;
      best.agreeing = count;
      best.gap_mm = Mean(g);
      best.flush_mm = Mean(f);
      best.gap_spread_mm = StandardDeviation(g);
      best.flush_spread_mm = StandardDeviation(f);
      best.gap_range_mm = *std::max_element(g.begin(), g.end()) - *std::min_element(g.begin(), g.end());
      best.flush_range_mm = *std::max_element(f.begin(), f.end()) - *std::min_element(f.begin(), f.end());
      best_spread = spread;
    }
  }
  // A tie between disjoint sets of one each: nothing agrees.
  if (best.agreeing == 1 && n > 1) best.agreeing = 0;
  return best;
}

}  // namespace monosl::gapflush
