#include "monosl/stripe/identity_bend.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <utility>

#include "monosl/core/fitting.h"
#include "monosl/core/geometry.h"
#include "monosl/core/statistics.h"
#include "monosl/stripe/identity_tuning.h"

namespace monosl::stripe::identity {

double Bend(const Context& c, const std::vector<Shape>& s, const Group& g, const std::vector<int>& plane_of_rank) {
  std::map<int, std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>>> per_cluster;  // point, point one pixel across
  std::map<int, std::vector<int>> ranks_in_cluster;
  for (size_t i = 0; i < g.shapes.size(); ++i) {
    const Shape& x = s[g.shapes[i]];
    const Plane& plane = c.sensor.laser_planes()[plane_of_rank[g.rank[i]]];
    auto& ranks = ranks_in_cluster[x.cluster];
    if (std::find(ranks.begin(), ranks.end(), g.rank[i]) == ranks.end()) ranks.push_back(g.rank[i]);
    for (const Knot& k : x.knots) {
      if (!k.ok) continue;
      const auto p = RayPlaneIntersection(Eigen::Vector3d::Zero(), k.ray, plane),
                 q = RayPlaneIntersection(Eigen::Vector3d::Zero(), k.ray_across, plane);
      if (p && q) per_cluster[x.cluster].push_back({*p, *q});
    }
  }
  double sum2 = 0;
  int count = 0;
  for (const auto& [cluster, points] : per_cluster) {
    if (ranks_in_cluster[cluster].size() < 3) continue;
    std::vector<Eigen::Vector3d> xyz;
    for (const auto& pq : points) xyz.push_back(pq.first);
    const PlaneFit fit = FitPlane(xyz);
    if (!fit.ok) continue;
    for (const auto& [p, q] : points) {
      const double per_px = std::abs(fit.plane.normal.dot(q - p));
      if (!(per_px > 1e-9)) continue;
      const double r = fit.plane.SignedDistance(p) / per_px;
      sum2 += r * r;
      ++count;
    }
  }
  return count ? std::sqrt(sum2 / count) : NAN;
}

size_t RuleOutBent(const std::vector<Shape>& s, const Group& g, std::vector<IdentityAlternative>* alternatives) {
  auto bend = [](const IdentityAlternative& a) { return std::isnan(a.bend_px) ? 1e300 : a.bend_px; };
  std::sort(alternatives->begin(), alternatives->end(),
            [&](const IdentityAlternative& x, const IdentityAlternative& y) { return bend(x) < bend(y); });
  std::vector<double> noise;
  for (int i : g.shapes) noise.push_back(s[i].noise_px);
  const double sigma = Median(noise);
  const double best = alternatives->front().bend_px;
  if (!std::isfinite(best) || best > std::max(kFlatNoise * sigma, kFlatFloorPx)) return alternatives->size();
  const double limit = std::max({kBendRatio * best, best + kBendNoise * sigma, kBendFloorPx});
  size_t live = 0;
  for (IdentityAlternative& a : *alternatives) {
    a.ruled_out = std::isfinite(a.bend_px) && a.bend_px >= limit;
    live += !a.ruled_out;
  }
  return live;  // sorted by bend, the ruled-out ones come last
}

}  // namespace monosl::stripe::identity
