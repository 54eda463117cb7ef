#pragma once

#include <vector>

namespace monosl::gapflush {

// Measurements that agree: the largest set whose gaps and flushes all lie
// within `tolerance` of one member's (of the ties, the one with the smallest
// spread), and their means. With two measurements that differ by more, no
// set holds more than one, and `agreeing` says so.
struct Consensus {
  std::vector<bool> used;  // per measurement
  int agreeing = 0;        // how many are used
  double gap_mm = 0.0, flush_mm = 0.0;                 // means of the used ones
  double gap_spread_mm = 0.0, flush_spread_mm = 0.0;   // their standard deviations
  double gap_range_mm = 0.0, flush_range_mm = 0.0;     // largest minus smallest
};

Consensus Agree(const std::vector<double>& gaps, const std::vector<double>& flushes, double tolerance);

}  // namespace monosl::gapflush
