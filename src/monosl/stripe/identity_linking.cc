#include "monosl/stripe/identity_linking.h"

#include <algorithm>
#include <climits>
#include <cmath>
#include <map>
#include <numeric>
#include <optional>

#include "monosl/core/statistics.h"
#include "monosl/stripe/identity_tuning.h"

namespace monosl::stripe::identity {
namespace {

// A link found between two clusters.
struct Link {
  int a, b;        // clusters
  int offset;      // rank in b = rank in a + offset
  double quality;  // lower is better
};

// What linking needs of a cluster, gathered once.
struct ClusterSummary {
  int id = -1;
  std::vector<int> members;  // its stripes' shapes
  double along0 = 1e300, along1 = -1e300;
  double light = 0;          // median intensity of its stripes
  double spacing0 = NAN, spacing1 = NAN;  // typical spacing of adjacent ranks at its start and end
  int lowest_rank = INT_MAX, highest_rank = INT_MIN;
};

// The typical spacing across between chains of adjacent ranks in a cluster, at `along`.
double RankSpacing(const std::vector<Shape>& s, const std::vector<int>& members, double along) {
  std::map<int, std::vector<double>> by_rank;
  for (int i : members) by_rank[s[i].rank].push_back(s[i].AcrossAt(along));
  std::vector<double> gaps;
  for (auto it = by_rank.begin(); it != by_rank.end() && std::next(it) != by_rank.end(); ++it) {
    gaps.push_back(std::abs(Median(std::next(it)->second) - Median(it->second)));
  }
  return gaps.empty() ? NAN : Median(gaps);
}

// The clusters of the stripes, in the order of their ids.
std::vector<ClusterSummary> SummariseClusters(const std::vector<Shape>& s) {
  std::map<int, ClusterSummary> by_id;
  for (size_t i = 0; i < s.size(); ++i) {
    if (!s[i].stripe) continue;
    ClusterSummary& c = by_id[s[i].cluster];
    c.id = s[i].cluster;
    c.members.push_back(static_cast<int>(i));
    c.along0 = std::min(c.along0, s[i].along0);
    c.along1 = std::max(c.along1, s[i].along1);
    c.lowest_rank = std::min(c.lowest_rank, s[i].rank);
    c.highest_rank = std::max(c.highest_rank, s[i].rank);
  }
  std::vector<ClusterSummary> out;
  for (auto& [id, c] : by_id) {
    std::vector<double> light;
    for (int i : c.members) light.push_back(s[i].intensity);
    c.light = Median(std::move(light));
    c.spacing0 = RankSpacing(s, c.members, c.along0);
    c.spacing1 = RankSpacing(s, c.members, c.along1);
    out.push_back(std::move(c));
  }
  return out;
}

// A link between two clusters that follow each other along the stripes (a
// joint between panels), when one rank offset makes their courses meet.
std::optional<Link> LinkClusters(const std::vector<Shape>& s, const ClusterSummary& a, const ClusterSummary& b,
                                 double nominal_spacing) {
  if (a.along1 > b.along0 + kMinOverlapPx) return std::nullopt;
  // Panels either side of a joint look alike; what is seen through the gap (a dark floor) does not.
  if (std::min(a.light, b.light) < kLinkLightShare * std::max(a.light, b.light)) return std::nullopt;
  double spacing = std::min(a.spacing1, b.spacing0);
  if (!std::isfinite(spacing)) spacing = std::isfinite(a.spacing1) ? a.spacing1 : b.spacing0;
  if (!std::isfinite(spacing)) spacing = nominal_spacing;
  if (!(spacing > 0)) return std::nullopt;
  const double junction = 0.5 * (a.along1 + b.along0);
  std::vector<double> across_b;
  for (int j : b.members) across_b.push_back(s[j].AcrossAt(junction));
  // Per rank offset (from the lowest possible), how far the courses miss each other.
  const int lowest = b.lowest_rank - a.highest_rank;
  std::vector<std::vector<double>> mismatch(b.highest_rank - a.lowest_rank - lowest + 1);
  for (int i : a.members) {
    const double across = s[i].AcrossAt(junction);
    for (size_t j = 0; j < b.members.size(); ++j) {
      mismatch[s[b.members[j]].rank - s[i].rank - lowest].push_back(std::abs(across_b[j] - across));
    }
  }
  double best = 1e300, rival = 1e300;
  int best_offset = 0;
  for (int k = 0; k < static_cast<int>(mismatch.size()); ++k) {
    if (mismatch[k].empty()) continue;
    const int offset = lowest + k;
    const double m = Median(std::move(mismatch[k]));
    if (m < best) {
      rival = best;
      best = m;
      best_offset = offset;
    } else {
      rival = std::min(rival, m);
    }
  }
  if (best > kLinkMatch * spacing || rival < kLinkRival * spacing) return std::nullopt;
  return Link{a.id, b.id, best_offset, best / spacing};
}

}  // namespace

std::vector<Group> GroupClusters(std::vector<Shape>& s, const Context& c) {
  const int n = static_cast<int>(s.size());
  const std::vector<ClusterSummary> clusters = SummariseClusters(s);
  // The nominal spacing of adjacent lines in the image at the working distance.
  double nominal_spacing = NAN;
  if (c.sensor.plane_count() > 1) {
    const double middle = 0.5 * (c.z_min + c.z_max);
    nominal_spacing = std::abs(AcrossOf(c.sensor.StripePixelAt(c.sensor.plane_count() - 1, middle) - c.sensor.StripePixelAt(0, middle), c.across)) /
                      (c.sensor.plane_count() - 1);
  }
  // Links between clusters, by their place in `clusters`.
  const int count = static_cast<int>(clusters.size());
  std::vector<Link> links;
  for (int a = 0; a < count; ++a) {
    // The clusters that begin where this one ends, nearest first: a joint's far side, or a
    // piece of wall or floor seen in between.
    std::vector<int> next;
    for (int b = 0; b < count; ++b)
      if (b != a && clusters[a].along1 <= clusters[b].along0 + kMinOverlapPx) next.push_back(b);
    std::sort(next.begin(), next.end(), [&](int x, int y) { return clusters[x].along0 < clusters[y].along0; });
    if (next.size() > kLinkReach) next.resize(kLinkReach);
    for (int b : next) {
      if (auto link = LinkClusters(s, clusters[a], clusters[b], nominal_spacing)) links.push_back({a, b, link->offset, link->quality});
    }
  }
  std::sort(links.begin(), links.end(), [](const Link& x, const Link& y) { return x.quality < y.quality; });
  // Offsets of clusters within their group (union by links, best first; conflicting links are skipped).
  std::vector<int> root(count), offset(count, 0);  // group root, rank offset from the root
  std::iota(root.begin(), root.end(), 0);
  for (const Link& l : links) {
    const int ra = root[l.a], rb = root[l.b];
    if (ra == rb) continue;
    // The same line has rank r in a and r + l.offset in b: b's ranks shift by offset_a − l.offset.
    const int shift = offset[l.a] - l.offset - offset[l.b];
    // A link that would spread the group over more ranks than there are lines is wrong (a
    // floor seen through the gap, its stripes shifted by whole line spacings).
    int low = INT_MAX, high = INT_MIN;
    for (int k = 0; k < count; ++k) {
      if (root[k] != ra && root[k] != rb) continue;
      const int moved = root[k] == rb ? shift : 0;
      low = std::min(low, clusters[k].lowest_rank + offset[k] + moved);
      high = std::max(high, clusters[k].highest_rank + offset[k] + moved);
    }
    if (high - low + 1 > c.sensor.plane_count()) continue;
    for (int k = 0; k < count; ++k) {
      if (root[k] == rb) {
        root[k] = ra;
        offset[k] += shift;
      }
    }
  }
  std::map<int, int> place;  // cluster id → its place in `clusters`
  for (int k = 0; k < count; ++k) place[clusters[k].id] = k;
  std::map<int, Group> groups;  // by root
  for (int i = 0; i < n; ++i) {
    if (!s[i].stripe) continue;
    const int k = place[s[i].cluster];
    Group& g = groups[root[k]];
    g.shapes.push_back(i);
    g.rank.push_back(s[i].rank + offset[k]);
  }
  std::vector<Group> out;
  for (auto& [id, g] : groups) {
    const int low = *std::min_element(g.rank.begin(), g.rank.end());
    for (int& r : g.rank) r -= low;
    g.ranks = *std::max_element(g.rank.begin(), g.rank.end()) + 1;
    out.push_back(std::move(g));
  }
  return out;
}

}  // namespace monosl::stripe::identity
