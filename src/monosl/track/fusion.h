#pragma once

#include <Eigen/Core>

namespace monosl::track {

// One feature space's estimate of the target (thesis 3.2.2).
struct CueEstimate {
  bool valid = false;
  Eigen::Vector2d centre{0, 0};
  double radius = 0.0;
  double rho = 0.0;  // Bhattacharyya coefficient against the model (eq. 3-20)
};

// The target position from the colour and shape estimates: eq. 3-21, 3-22
// (each weighted by its ρ) when both are valid and agree within half a
// radius. When they disagree they are two hypotheses — the colour drawn to
// a patch of the same hue beside the target, say — and their weighted mean
// would be neither, so the one with the larger ρ is taken. With one valid
// estimate, that one.
Eigen::Vector2d FuseEstimates(const CueEstimate& colour, const CueEstimate& shape);

}  // namespace monosl::track
