#pragma once

// What the laser-line decision works on: each chain of stripe pieces summed
// up as a shape (knots along it with their rays), and the context of the
// sensor it was seen with (docs/line_identity.md).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <vector>

#include "monosl/core/sensor.h"
#include "monosl/stripe/identity_tuning.h"
#include "monosl/stripe/stripe_types.h"

namespace monosl::stripe::identity {

// One point of a chain's course: the median of its centres in a window along it.
struct Knot {
  double along = 0, across = 0;
  Eigen::Vector2d pixel{0, 0};
  Eigen::Vector3d ray{0, 0, 1};         // camera frame
  Eigen::Vector3d ray_across{0, 0, 1};  // the ray one pixel further across the stripes
  bool ok = false;
};

// A chain as the decision sees it: its knots, extent, light and noise, and its cluster and rank.
struct Shape {
  std::vector<Knot> knots;
  double along0 = 0, along1 = 0, intensity = 0, noise_px = 0.05;
  int points = 0;
  bool stripe = true;
  bool deferred = false;  // a stripe whose rank the order leaves open: placed after its neighbours are decided
  int cluster = -1, rank = 0;

  // Position across the stripes at `along`, straight on beyond the ends.
  double AcrossAt(double along) const {
    if (knots.size() == 1) return knots.front().across;
    size_t i = 1;
    while (i + 1 < knots.size() && knots[i].along < along) ++i;
    const Knot& a = knots[i - 1];
    const Knot& b = knots[i];
    const double t = b.along > a.along ? (along - a.along) / (b.along - a.along) : 0.0;
    return a.across + t * (b.across - a.across);
  }
};

// Where a chain lies on one laser plane.
struct Reach {
  bool plausible = false;  // within options.alternative_margin of the working range
  double depth = 0.0;      // median along laser Z (mm)
};

// What every step needs of the sensor and the options.
struct Context {
  const Sensor& sensor;
  const StripeOptions& options;
  bool across;  // stripes across the image: along = x, across = y
  double z_min, z_max;  // working range, or a span about the nominal distance
  double lo, hi;        // reach of the alternatives
  Eigen::Isometry3d laser_from_camera;
};

// An image point's position along the stripes and across them.
inline double Along(const Eigen::Vector2d& p, bool across) { return across ? p.x() : p.y(); }
inline double AcrossOf(const Eigen::Vector2d& p, bool across) { return across ? p.y() : p.x(); }

// The sensor's working range (or a span about its nominal distance) and the alternatives' reach.
Context MakeContext(const Sensor& sensor, const StripeOptions& options);

// Knots of a chain: the median of its points in windows along it, with their rays.
Shape MakeShape(const Context& c, const StripeResult& result, const StripeChain& chain);

// How deep along laser Z the chain lies on `plane`, and whether that is within reach.
Reach ReachOf(const Context& c, const Shape& s, int plane);

// Planes whose band over the working range (widened by range_margin) holds the piece.
std::vector<int> CandidatePlanes(const Context& c, const StripePiece& piece);

// Columns (or rows) two chains share along the stripes (px; negative: apart).
inline double Overlap(const Shape& a, const Shape& b) { return std::min(a.along1, b.along1) - std::max(a.along0, b.along0); }

// Chains that share columns over much of the shorter one: stripes of one
// surface. A chain seen through a gap, or on the far side of a joint that
// runs aslant, shares only a little with its neighbours and stays apart.
inline bool Overlapping(const Shape& a, const Shape& b) {
  const double shorter = std::min(a.along1 - a.along0, b.along1 - b.along0);
  return Overlap(a, b) >= std::max(kMinOverlapPx, kMinOverlapShare * shorter);
}

// How far b lies below a (positive: further across) where both hold points.
inline double AcrossDifference(const Shape& a, const Shape& b) {
  const double from = std::max(a.along0, b.along0), to = std::min(a.along1, b.along1);
  double sum = 0;
  for (int k = 0; k < 5; ++k) {
    const double along = from + (to - from) * (k + 0.5) / 5.0;
    sum += b.AcrossAt(along) - a.AcrossAt(along);
  }
  return sum / 5.0;
}

}  // namespace monosl::stripe::identity
