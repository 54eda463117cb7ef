#include "monosl/testing/circle_truth.h"

#include <algorithm>
#include <cmath>

#include "monosl/core/error.h"

namespace monosl::testing {

void MatchCirclesToTruth(const std::vector<circles::Circle>& found, const nlohmann::json& truth, double tolerance_px, CircleScore* score) {
  if (!truth.contains("circles") || !truth["circles"].is_array()) throw Error("the truth has no circles (make it with `monosl simulate circles`)");
  std::vector<bool> used(found.size(), false);
  for (const auto& t : truth["circles"]) {
    const Eigen::Vector2d centre(t["x"].get<double>(), t["y"].get<double>());
    const double r = t["r"].get<double>();
    const bool expected = t["expected"].get<bool>();
    int best = -1;
    for (size_t i = 0; i < found.size(); ++i) {
      if (used[i]) continue;
      const double d = (found[i].centre - centre).norm();
      if (d <= tolerance_px && std::abs(found[i].radius - r) <= std::max(1.5, 0.05 * r) &&
          (best < 0 || d < (found[best].centre - centre).norm())) {
        best = static_cast<int>(i);
      }
    }
    if (best >= 0) used[best] = true;
    if (!expected) continue;
    ++score->expected;
    if (best >= 0) {
      ++score->true_positives;
      const double d = (found[best].centre - centre).norm();
      score->centre_error_sum += d;
      score->centre_error_max = std::max(score->centre_error_max, d);
      score->radius_error_sum += std::abs(found[best].radius - r);
    }
  }
  // Unmatched detections are false, unless they sit on a circle that was not required.
  for (size_t i = 0; i < found.size(); ++i) {
    if (used[i]) continue;
    bool on_partial = false;
    for (const auto& t : truth["circles"]) {
      if ((found[i].centre - Eigen::Vector2d(t["x"].get<double>(), t["y"].get<double>())).norm() < 0.3 * t["r"].get<double>()) {
        on_partial = on_partial || !t["expected"].get<bool>();
      }
    }
    score->false_positives += !on_partial;
  }
}

}  // namespace monosl::testing
