#include "monosl/stripe/identity_clusters.h"

#include <map>

#include "monosl/core/statistics.h"
#include "monosl/core/union_find.h"
#include "monosl/stripe/identity_ranking.h"
#include "monosl/stripe/identity_tuning.h"

namespace monosl::stripe::identity {
namespace {

// Clusters of overlapping chains.
void FindClusters(std::vector<Shape>& s) {
  const int n = static_cast<int>(s.size());
  UnionFind clusters(n);
  for (int a = 0; a < n; ++a)
    for (int b = a + 1; b < n; ++b)
      if (s[a].stripe && s[b].stripe && Overlapping(s[a], s[b])) clusters.Join(a, b);
  for (int a = 0; a < n; ++a) s[a].cluster = s[a].stripe ? clusters.Find(a) : -1;
}

// Leaves out chains fainter than kFaintShare of their cluster's median light.
void DropFaint(std::vector<Shape>& s) {
  std::map<int, std::vector<double>> light;
  for (const Shape& x : s)
    if (x.stripe) light[x.cluster].push_back(x.intensity);
  std::map<int, double> typical;
  for (auto& [cluster, levels] : light) typical[cluster] = Median(std::move(levels));
  for (Shape& x : s)
    if (x.stripe && x.intensity < kFaintShare * typical[x.cluster]) x.stripe = false;
}

// In a cluster ranked deeper than there are lines, leaves out the ranks that
// are no stripe's: far fainter, or far shorter (a glint, a patch of a wall),
// than the cluster's typical rank.
void DropWeakRanks(std::vector<Shape>& s, int planes) {
  std::map<int, std::map<int, double>> points, light;  // cluster → rank → points, light·points
  for (const Shape& x : s) {
    if (!x.stripe) continue;
    points[x.cluster][x.rank] += x.points;
    light[x.cluster][x.rank] += x.intensity * x.points;
  }
  for (const auto& [cluster, ranks] : points) {
    if (static_cast<int>(ranks.size()) <= planes) continue;
    std::vector<double> counts, levels;
    for (const auto& [rank, n] : ranks) {
      counts.push_back(n);
      levels.push_back(light[cluster][rank] / n);
    }
    const double typical_points = Median(counts), typical_light = Median(levels);
    for (Shape& x : s) {
      if (!x.stripe || x.cluster != cluster) continue;
      const double n = ranks.at(x.rank), level = light[cluster][x.rank] / n;
      if (n < kWeakRankShare * typical_points || level < kCrowdedFaintShare * typical_light) x.stripe = false;
    }
  }
}

}  // namespace

void RankClusters(std::vector<Shape>& s, double same_course_px, int planes) {
  FindClusters(s);
  DropFaint(s);
  FindClusters(s);
  Rank(s, same_course_px);
  // More stripes in order than lines: the weak ones among them are reflections or glints.
  DropWeakRanks(s, planes);
  FindClusters(s);
  Rank(s, same_course_px);
}

}  // namespace monosl::stripe::identity
