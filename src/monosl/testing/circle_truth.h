#pragma once

#include <nlohmann/json.hpp>
#include <vector>

#include "monosl/circles/circle.h"

namespace monosl::testing {

// Detections scored against a simulator truth file's "circles" (the
// `circles` scene, docs/formats.md).
struct CircleScore {
  int true_positives = 0, false_positives = 0, expected = 0;
  double centre_error_sum = 0, radius_error_sum = 0, centre_error_max = 0;
  double Precision() const { return true_positives + false_positives ? double(true_positives) / (true_positives + false_positives) : 0; }
  double Recall() const { return expected ? double(true_positives) / expected : 0; }
  double F() const { return Precision() + Recall() > 0 ? 2 * Precision() * Recall() / (Precision() + Recall()) : 0; }
};

// Detections matched one-to-one to the truth: a match has its centre within
// `tolerance_px` and its radius within max(1.5 px, 5 %). Truth circles with
// less than half their rim in view are neither required nor counted against.
// Adds to `score`. Throws monosl::Error for a truth without circles.
void MatchCirclesToTruth(const std::vector<circles::Circle>& found, const nlohmann::json& truth, double tolerance_px, CircleScore* score);

}  // namespace monosl::testing
