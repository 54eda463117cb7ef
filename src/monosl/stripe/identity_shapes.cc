#include "monosl/stripe/identity_shapes.h"

#include <algorithm>
#include <cmath>

#include "monosl/core/geometry.h"
#include "monosl/core/statistics.h"
#include "monosl/stripe/identity_tuning.h"

namespace monosl::stripe::identity {

Context MakeContext(const Sensor& sensor, const StripeOptions& options) {
  Context c{sensor, options, sensor.stripe_direction() == StripeDirection::kAcross, 0, 0, 0, 0, sensor.laser_from_camera()};
  if (sensor.working_range()) {
    c.z_min = sensor.working_range()->min_mm;
    c.z_max = sensor.working_range()->max_mm;
  } else {
    c.z_min = 0.7 * sensor.nominal_distance_mm();
    c.z_max = 1.4 * sensor.nominal_distance_mm();
  }
  const double span = c.z_max - c.z_min;
  c.lo = std::max(0.05 * c.z_min, c.z_min - options.alternative_margin * span);
  c.hi = c.z_max + options.alternative_margin * span;
  return c;
}

Shape MakeShape(const Context& c, const StripeResult& result, const StripeChain& chain) {
  Shape s;
  for (int k : chain.pieces) s.points += static_cast<int>(result.pieces[k].points.size());
  std::vector<Eigen::Vector2d> points;
  points.reserve(s.points);
  for (int k : chain.pieces) {
    for (const StripePoint& p : result.pieces[k].points) points.push_back(p.pixel);
  }
  const auto before = [&](const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return Along(a, c.across) < Along(b, c.across); };
  if (!std::is_sorted(points.begin(), points.end(), before)) std::sort(points.begin(), points.end(), before);  // overlapping pieces
  s.intensity = chain.mean_intensity;
  s.along0 = Along(points.front(), c.across);
  s.along1 = Along(points.back(), c.across);
  const double spacing = std::max(kKnotSpacingPx, (s.along1 - s.along0) / kMaxKnots);
  for (size_t i = 0; i < points.size();) {
    const double start = Along(points[i], c.across);
    std::vector<double> along, across;
    for (; i < points.size() && Along(points[i], c.across) < start + spacing; ++i) {
      along.push_back(Along(points[i], c.across));
      across.push_back(AcrossOf(points[i], c.across));
    }
    if (along.size() < 3 && !s.knots.empty()) continue;
    Knot k;
    k.along = Median(std::move(along));
    k.across = Median(std::move(across));
    k.pixel = c.across ? Eigen::Vector2d(k.along, k.across) : Eigen::Vector2d(k.across, k.along);
    const Eigen::Vector2d step = c.across ? Eigen::Vector2d(0, 1) : Eigen::Vector2d(1, 0);
    const auto ray = c.sensor.camera().PixelToRay(k.pixel);
    const auto ray_across = c.sensor.camera().PixelToRay(k.pixel + step);
    k.ok = ray.has_value() && ray_across.has_value();
    if (k.ok) {
      k.ray = *ray;
      k.ray_across = *ray_across;
    }
    s.knots.push_back(k);
  }
  // Scatter of the knots about their local course: second differences.
  if (s.knots.size() >= 5) {
    double sum2 = 0;
    for (size_t i = 1; i + 1 < s.knots.size(); ++i) {
      const double d2 = s.knots[i - 1].across - 2.0 * s.knots[i].across + s.knots[i + 1].across;
      sum2 += d2 * d2;
    }
    s.noise_px = std::max(0.01, std::sqrt(sum2 / (s.knots.size() - 2) / 6.0));
  }
  return s;
}

Reach ReachOf(const Context& c, const Shape& s, int plane) {
  Reach r;
  const Plane& p = c.sensor.laser_planes()[plane];
  std::vector<double> depths;
  depths.reserve(s.knots.size());
  for (const Knot& k : s.knots) {
    if (!k.ok) continue;
    const auto q = RayPlaneIntersection(Eigen::Vector3d::Zero(), k.ray, p);
    if (q) depths.push_back((c.laser_from_camera * *q).z());
  }
  if (depths.empty()) return r;
  const bool enough = depths.size() >= kPlausibleShare * s.knots.size();
  // A tilted surface takes a stripe through a span of depths: its middle must lie within reach.
  r.depth = Median(std::move(depths));
  r.plausible = enough && r.depth >= c.lo && r.depth <= c.hi;
  return r;
}

std::vector<int> CandidatePlanes(const Context& c, const StripePiece& piece) {
  std::vector<int> planes;
  const double margin = c.options.range_margin * (c.z_max - c.z_min);
  const size_t n = piece.points.size();
  std::vector<Eigen::Vector3d> rays;
  for (int s = 0; s < kCandidateSamples; ++s) {
    const auto ray = c.sensor.camera().PixelToRay(piece.points[n == 1 ? 0 : s * (n - 1) / (kCandidateSamples - 1)].pixel);
    if (ray) rays.push_back(*ray);
  }
  for (int plane = 0; plane < c.sensor.plane_count(); ++plane) {
    int inside = 0;
    for (const Eigen::Vector3d& ray : rays) {
      const auto q = RayPlaneIntersection(Eigen::Vector3d::Zero(), ray, c.sensor.laser_planes()[plane]);
      if (!q) continue;
      const double z = (c.laser_from_camera * *q).z();
      inside += z >= c.z_min - margin && z <= c.z_max + margin;
    }
    if (inside >= kCandidateShare * kCandidateSamples) planes.push_back(plane);
  }
  return planes;
}

}  // namespace monosl::stripe::identity
