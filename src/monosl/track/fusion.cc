#include "monosl/track/fusion.h"

#include <algorithm>

namespace monosl::track {

Eigen::Vector2d FuseEstimates(const CueEstimate& colour, const CueEstimate& shape) {
  if (!colour.valid) return shape.centre;
  if (!shape.valid) return colour.centre;
  const double agreement = 0.5 * std::max(shape.radius, 4.0);
  if ((colour.centre - shape.centre).norm() > agreement) return shape.rho >= colour.rho ? shape.centre : colour.centre;
  const double total = colour.rho + shape.rho;
  if (total <= 0) return 0.5 * (colour.centre + shape.centre);
  return (colour.rho * colour.centre + shape.rho * shape.centre) / total;
}

}  // namespace monosl::track
