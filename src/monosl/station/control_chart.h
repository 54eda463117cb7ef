#pragma once

#include <optional>
#include <string>
#include <vector>

#include "monosl/station/capability.h"

namespace monosl::station {

// The run rules a control chart is read with (docs/station.md "SPC"): the
// Western Electric zone rules, and the run and trend rules of seven points
// that automotive plants use (AIAG SPC manual; Western Electric's own run
// rule asks for eight, Nelson's trend rule for six).
enum class ControlRule {
  kBeyondThreeSigma,       // one point beyond a control limit
  kTwoOfThreeBeyondTwo,    // 2 of 3 in a row beyond 2σ, on one side
  kFourOfFiveBeyondOne,    // 4 of 5 in a row beyond 1σ, on one side
  kRunOfSeven,             // 7 in a row on one side of the centre line
  kTrendOfSeven,           // 7 in a row each higher (or each lower) than the one before
};
const char* ToString(ControlRule rule);

struct RuleBreak {
  ControlRule rule;
  int index = 0;     // the point at which the rule is broken (the last of its run)
  std::string side;  // "high" or "low"
};

// An individuals chart (X / moving range) of a value over parts, oldest
// first: centre line the mean, σ estimated from the mean moving range
// (MR̄ / d2, d2 = 1.128), control limits at ±3σ; capability against the band.
struct ControlChart {
  std::vector<double> values;
  double centre = 0.0;
  std::optional<double> sigma, lower_limit, upper_limit;  // unset with fewer than 2 values or no spread
  Capability capability;
  std::vector<RuleBreak> breaks;  // every rule broken, by point
};

ControlChart IndividualsChart(std::vector<double> values, double nominal, double tolerance);

}  // namespace monosl::station
