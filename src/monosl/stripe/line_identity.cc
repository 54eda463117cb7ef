#include "monosl/stripe/line_identity.h"

#include <algorithm>
#include <climits>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <map>
#include <numeric>

#include "monosl/core/fitting.h"
#include "monosl/core/geometry.h"
#include "monosl/core/statistics.h"
#include "monosl/core/union_find.h"
#include "monosl/stripe/chains.h"

namespace monosl::stripe {
namespace {

constexpr double kAutoChainShare = 0.03;  // chains shorter than this share of the image along the stripes are not stripes
constexpr double kKnotSpacingPx = 12.0;  // a chain is summed up by one point (its median) per this much along it
constexpr int kMaxKnots = 32;            // at most this many of them are used
constexpr double kMinOverlapPx = 12.0;   // chains sharing fewer columns do not constrain each other's order …
constexpr double kMinOverlapShare = 0.5; // … nor less than this share of the shorter one
constexpr double kFaintShare = 0.3;      // chains fainter than this share of their cluster's median are reflections …
constexpr double kCrowdedFaintShare = 0.6;  // … and this share where a cluster holds more stripes than there are lines,
constexpr double kWeakRankShare = 0.25;     // … or this share of the typical rank's points
constexpr double kPlausibleShare = 0.9;  // share of a chain's knots that must meet the plane in front of the camera
constexpr int kCandidateSamples = 5;     // points of a piece tested against each plane's band
constexpr double kCandidateShare = 0.75;
// Geometry decides only with a flat best fit and a clear margin to every other alternative.
constexpr double kFlatNoise = 4.0, kFlatFloorPx = 0.12;
constexpr double kBendRatio = 3.0, kBendNoise = 6.0, kBendFloorPx = 0.15;
// Clusters are linked across a joint when one rank offset matches within this share of the line
// spacing and the next best does not within the second.
constexpr double kLinkMatch = 0.3, kLinkRival = 0.6;
constexpr double kLinkLightShare = 0.5;  // … and when their stripes are alike in brightness
constexpr size_t kLinkReach = 4;         // a cluster is linked to at most this many clusters that follow it
constexpr double kSameLinePx = 4.0;      // a broken stripe's halves meet within this across

struct Knot {
  double along = 0, across = 0;
  Eigen::Vector2d pixel{0, 0};
  Eigen::Vector3d ray{0, 0, 1};         // camera frame
  Eigen::Vector3d ray_across{0, 0, 1};  // the ray one pixel further across the stripes
  bool ok = false;
};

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

struct Reach {
  bool plausible = false;  // within options.alternative_margin of the working range
  double depth = 0.0;      // median along laser Z (mm)
};

struct Context {
  const Sensor& sensor;
  const StripeOptions& options;
  bool across;  // stripes across the image: along = x, across = y
  double z_min, z_max;  // working range, or a span about the nominal distance
  double lo, hi;        // reach of the alternatives
  Eigen::Isometry3d laser_from_camera;
};

double Along(const Eigen::Vector2d& p, bool across) { return across ? p.x() : p.y(); }
double AcrossOf(const Eigen::Vector2d& p, bool across) { return across ? p.y() : p.x(); }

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

// Knots of a chain: the median of its points in windows along it, with their rays.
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

// Planes whose band over the working range (widened by range_margin) holds the piece.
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

double Overlap(const Shape& a, const Shape& b) { return std::min(a.along1, b.along1) - std::max(a.along0, b.along0); }

// Chains that share columns over much of the shorter one: stripes of one
// surface. A chain seen through a gap, or on the far side of a joint that
// runs aslant, shares only a little with its neighbours and stays apart.
bool Overlapping(const Shape& a, const Shape& b) {
  const double shorter = std::min(a.along1 - a.along0, b.along1 - b.along0);
  return Overlap(a, b) >= std::max(kMinOverlapPx, kMinOverlapShare * shorter);
}

// How far b lies below a (positive: further across) where both hold points.
double AcrossDifference(const Shape& a, const Shape& b) {
  const double from = std::max(a.along0, b.along0), to = std::min(a.along1, b.along1);
  double sum = 0;
  for (int k = 0; k < 5; ++k) {
    const double along = from + (to - from) * (k + 0.5) / 5.0;
    sum += b.AcrossAt(along) - a.AcrossAt(along);
  }
  return sum / 5.0;
}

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

// Ranks every cluster's chains by the order across the stripes (the longest
// chain of "above" relations); a cycle (crossing chains) drops its faintest chain.
// A chain ranked from the top of its cluster may rank differently from the
// bottom: a stripe broken in two, one half with no stripe above it in its
// columns. Such a chain takes the rank of a chain of the cluster whose course
// it continues, or else is deferred: left out of the decision and placed
// between its decided neighbours afterwards.
void DeferOpenRanks(std::vector<Shape>& s, const std::vector<std::vector<int>>& below) {
  const int n = static_cast<int>(s.size());
  std::vector<int> height(n, -1);
  std::function<int(int)> height_of = [&](int a) {
    if (height[a] >= 0) return height[a];
    int h = 0;
    for (int b : below[a]) h = std::max(h, height_of(b) + 1);
    return height[a] = h;
  };
  std::map<int, int> depth;
  for (int a = 0; a < n; ++a)
    if (s[a].stripe) depth[s[a].cluster] = std::max(depth[s[a].cluster], s[a].rank + 1);
  std::vector<int> from_bottom(n, 0);
  for (int a = 0; a < n; ++a)
    if (s[a].stripe) from_bottom[a] = depth[s[a].cluster] - 1 - height_of(a);
  for (int a = 0; a < n; ++a) {
    if (!s[a].stripe || from_bottom[a] == s[a].rank) continue;
    // The chain whose course this one continues (or is continued by), of a settled rank.
    int same = -1;
    double nearest = 1e300;
    for (int b = 0; b < n; ++b) {
      if (b == a || !s[b].stripe || s[b].cluster != s[a].cluster || Overlapping(s[a], s[b]) || from_bottom[b] != s[b].rank) continue;
      const bool after = s[b].along0 >= s[a].along0;
      const double junction = after ? 0.5 * (s[a].along1 + s[b].along0) : 0.5 * (s[b].along1 + s[a].along0);
      const double offset = std::abs(s[a].AcrossAt(junction) - s[b].AcrossAt(junction));
      if (offset < nearest && s[b].rank >= s[a].rank && s[b].rank <= from_bottom[a]) {
        nearest = offset;
        same = b;
      }
    }
    if (same >= 0 && nearest <= kSameLinePx) {
      s[a].rank = s[same].rank;
    } else {
      s[a].stripe = false;
      s[a].deferred = true;
    }
  }
}

void Rank(std::vector<Shape>& s, double same_course_px) {
  const int n = static_cast<int>(s.size());
  for (bool again = true; again;) {
    again = false;
    std::vector<std::vector<int>> below(n);
    std::vector<int> incoming(n, 0);
    std::map<int, std::vector<int>> members;  // cluster → its stripes
    for (int a = 0; a < n; ++a)
      if (s[a].stripe) members[s[a].cluster].push_back(a);
    for (const auto& [cluster, m] : members)
      for (int a : m)
        for (int b : m) {
          if (a == b || !Overlapping(s[a], s[b])) continue;
          if (AcrossDifference(s[a], s[b]) > same_course_px) {
            below[a].push_back(b);
            ++incoming[b];
          }
        }
    std::vector<int> ready;
    for (int a = 0; a < n; ++a) {
      s[a].rank = 0;
      if (s[a].stripe && incoming[a] == 0) ready.push_back(a);
    }
    while (!ready.empty()) {
      const int a = ready.back();
      ready.pop_back();
      for (int b : below[a]) {
        s[b].rank = std::max(s[b].rank, s[a].rank + 1);
        if (--incoming[b] == 0) ready.push_back(b);
      }
    }
    int faintest = -1;
    for (int a = 0; a < n; ++a) {
      if (s[a].stripe && incoming[a] > 0 && (faintest < 0 || s[a].intensity < s[faintest].intensity)) faintest = a;
    }
    if (faintest >= 0) {
      s[faintest].stripe = false;
      again = true;
      continue;
    }
    DeferOpenRanks(s, below);
  }
}

// Clusters of chains, reflections and glints left out, ranked across the stripes.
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

struct Group {
  std::vector<int> shapes;  // indices into the shapes
  std::vector<int> rank;    // per shape: rank within the group
  int ranks = 0;
};

// Groups of clusters joined by links, each shape with its rank in the group.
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

// How far a group's stripes stray from one flat surface per cluster under an
// assignment (RMS, image px across the stripes); NaN when no cluster holds
// three ranks or more (two lines always fit a plane).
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

std::string LinesText(const std::vector<int>& planes) {
  std::vector<int> sorted = planes;
  std::sort(sorted.begin(), sorted.end());
  sorted.erase(std::unique(sorted.begin(), sorted.end()), sorted.end());
  if (sorted.size() == 1) return "line " + std::to_string(sorted[0]);
  bool contiguous = sorted.back() - sorted.front() + 1 == static_cast<int>(sorted.size());
  if (contiguous) return "lines " + std::to_string(sorted.front()) + "–" + std::to_string(sorted.back());
  std::string text = "lines ";
  for (size_t i = 0; i < sorted.size(); ++i) text += (i ? ", " : "") + std::to_string(sorted[i]);
  return text;
}

// "lines 1–4 at 268 mm or lines 0–3 at 300 mm (beyond the working range)".
std::string Describe(const std::vector<IdentityAlternative>& alternatives) {
  std::string text;
  const size_t shown = std::min<size_t>(alternatives.size(), 3);
  for (size_t i = 0; i < shown; ++i) {
    const IdentityAlternative& a = alternatives[i];
    char part[160];
    std::snprintf(part, sizeof part, "%s at %.0f mm%s", LinesText(a.planes).c_str(), a.depth_mm, a.in_range ? "" : " (beyond the working range)");
    text += (i == 0 ? "" : i + 1 == shown && shown == alternatives.size() ? " or " : ", ") + std::string(part);
  }
  if (alternatives.size() > shown) text += " or " + std::to_string(alternatives.size() - shown) + " more";
  return text;
}

// Every order-keeping assignment of a group's ranks to planes under which
// each chain lies within reach of the working range.
std::vector<std::vector<int>> Alternatives(const Group& g, int planes, const std::vector<std::vector<Reach>>& reach) {
  std::vector<std::vector<int>> shapes_of_rank(g.ranks);
  for (size_t i = 0; i < g.shapes.size(); ++i) shapes_of_rank[g.rank[i]].push_back(g.shapes[i]);
  std::vector<std::vector<int>> out;
  std::vector<int> plane_of_rank(g.ranks);
  std::function<void(int, int)> place = [&](int rank, int first_plane) {
    if (rank == g.ranks) {
      out.push_back(plane_of_rank);
      return;
    }
    for (int p = first_plane; p <= planes - (g.ranks - rank); ++p) {
      bool fits = true;
      for (int shape : shapes_of_rank[rank]) fits = fits && reach[shape][p].plausible;
      if (!fits) continue;
      plane_of_rank[rank] = p;
      place(rank + 1, p + 1);
    }
  };
  if (g.ranks <= planes) place(0, 0);
  return out;
}

IdentityAlternative MakeAlternative(const Context& c, const std::vector<Shape>& s, const Group& g,
                                    const std::vector<int>& plane_of_rank, const std::vector<std::vector<Reach>>& reach) {
  IdentityAlternative a;
  std::vector<double> depths;
  for (size_t i = 0; i < g.shapes.size(); ++i) {
    const int plane = plane_of_rank[g.rank[i]];
    a.planes.push_back(plane);
    for (int k = 0; k < std::max(1, s[g.shapes[i]].points / 100); ++k) depths.push_back(reach[g.shapes[i]][plane].depth);
  }
  a.first_plane = *std::min_element(a.planes.begin(), a.planes.end());
  a.last_plane = *std::max_element(a.planes.begin(), a.planes.end());
  a.depth_mm = Median(depths);
  a.in_range = a.depth_mm >= c.z_min && a.depth_mm <= c.z_max;
  a.bend_px = Bend(c, s, g, plane_of_rank);
  return a;
}

// Marks the alternatives geometry rules out: with the stripes on a flat
// surface (within the noise) under the best, those that bend it by a clear
// margin more. Sorts them, the live ones first, least bent first; returns how many live.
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

// Decides a group: its alternatives, the basis of the decision, its description.
IdentityGroup DecideGroup(const Context& c, const std::vector<Shape>& s, const Group& g, const std::vector<std::vector<Reach>>& reach) {
  IdentityGroup out;
  for (int i : g.shapes) out.points += s[i].points;
  const int planes = c.sensor.plane_count();
  const std::vector<std::vector<int>> assignments = Alternatives(g, planes, reach);
  for (const auto& a : assignments) out.alternatives.push_back(MakeAlternative(c, s, g, a, reach));
  if (g.ranks > planes) {
    out.description = std::to_string(g.ranks) + " stripes in order across the image, but the sensor has " + std::to_string(planes) +
                      " laser line" + (planes == 1 ? "" : "s");
    return out;
  }
  if (out.alternatives.empty()) {
    out.description = "no assignment of the laser lines puts these stripes within reach of the working range";
    return out;
  }
  if (out.alternatives.size() == 1) {
    out.basis = g.ranks == planes ? IdentityBasis::kAllLinesInView : IdentityBasis::kWorkingRange;
  } else {
    if (RuleOutBent(s, g, &out.alternatives) == 1) out.basis = IdentityBasis::kGeometry;
  }
  std::vector<IdentityAlternative> live;
  for (const IdentityAlternative& a : out.alternatives)
    if (!a.ruled_out) live.push_back(a);
  if (out.basis != IdentityBasis::kUndecided) live.resize(1);
  out.description = Describe(live);
  return out;
}

double Confidence(IdentityBasis basis) {
  switch (basis) {
    case IdentityBasis::kAllLinesInView: return 1.0;
    case IdentityBasis::kWorkingRange: return 0.95;
    case IdentityBasis::kGeometry: return 0.9;
    case IdentityBasis::kUndecided: return 0.0;
  }
  return 0.0;
}

}  // namespace

// Places each deferred chain (its rank left open by the order) on the one
// plane its decided neighbours leave it: strictly between the planes of the
// chains above and below it in its columns, within reach of the working
// range; or on the plane of a decided chain whose course it continues.
void PlaceDeferred(const Context& c, const std::vector<Shape>& s, const std::vector<std::vector<Reach>>& reach, StripeResult* result) {
  for (size_t u = 0; u < s.size(); ++u) {
    if (!s[u].deferred) continue;
    int above = -1, below = c.sensor.plane_count(), group = -1, continued = -1;
    for (size_t v = 0; v < s.size(); ++v) {
      const StripeChain& chain = result->chains[v];
      if (v == u || chain.plane < 0 || s[v].cluster != s[u].cluster) continue;
      if (Overlapping(s[u], s[v])) {
        if (AcrossDifference(s[v], s[u]) > 0) {
          above = std::max(above, chain.plane);
        } else {
          below = std::min(below, chain.plane);
        }
        group = chain.group;
        continue;
      }
      const bool after = s[v].along0 >= s[u].along0;
      const double junction = after ? 0.5 * (s[u].along1 + s[v].along0) : 0.5 * (s[v].along1 + s[u].along0);
      if (std::abs(s[u].AcrossAt(junction) - s[v].AcrossAt(junction)) <= kSameLinePx) continued = static_cast<int>(v);
    }
    int plane = -1, fits = 0;
    if (continued >= 0) {
      plane = result->chains[continued].plane;
      group = result->chains[continued].group;
      fits = plane > above && plane < below;
    } else {
      for (int p = above + 1; p < below; ++p) {
        if (reach[u][p].plausible) {
          plane = p;
          ++fits;
        }
      }
    }
    if (fits != 1 || group < 0) continue;
    IdentityGroup& g = result->groups[group];
    if (g.basis == IdentityBasis::kUndecided) continue;
    StripeChain& chain = result->chains[u];
    chain.plane = plane;
    chain.group = group;
    g.chains.push_back(static_cast<int>(u));
    g.alternatives.front().planes.push_back(plane);
    g.points += s[u].points;
    for (int k : chain.pieces) {
      result->pieces[k].plane = plane;
      result->pieces[k].confidence = Confidence(g.basis);
    }
  }
}

double MinimumChainLength(int along_extent_px, const StripeOptions& options) {
  if (options.min_chain_length_px > 0) return options.min_chain_length_px;
  return std::max<double>(options.min_piece_length_px, kAutoChainShare * along_extent_px);
}

void DecideLaserLines(const Sensor& sensor, const StripeOptions& options, StripeResult* result) {
  const Context c = MakeContext(sensor, options);
  for (StripePiece& piece : result->pieces) {
    piece.candidate_planes = CandidatePlanes(c, piece);
    piece.plane = -1;
    piece.confidence = 0.0;
  }
  result->groups.clear();
  const int planes = sensor.plane_count();
  std::vector<Shape> shapes;
  std::vector<std::vector<Reach>> reach;
  const double min_length = MinimumChainLength(c.across ? sensor.camera().width() : sensor.camera().height(), options);
  for (const StripeChain& chain : result->chains) {
    shapes.push_back(MakeShape(c, *result, chain));
    std::vector<Reach> r(planes);
    bool any = false;
    for (int p = 0; p < planes; ++p) {
      r[p] = ReachOf(c, shapes.back(), p);
      any = any || r[p].plausible;
    }
    shapes.back().stripe = any && LooksLikeStripe(chain, min_length);
    reach.push_back(std::move(r));
  }
  RankClusters(shapes, std::max(2.0, 2.0 * result->stripe_sigma_px), planes);
  for (const Group& g : GroupClusters(shapes, c)) {
    IdentityGroup decided = DecideGroup(c, shapes, g, reach);
    const int index = static_cast<int>(result->groups.size());
    for (size_t i = 0; i < g.shapes.size(); ++i) {
      StripeChain& chain = result->chains[g.shapes[i]];
      chain.group = index;
      decided.chains.push_back(g.shapes[i]);
      chain.plane = decided.basis == IdentityBasis::kUndecided ? -1 : decided.alternatives.front().planes[i];
      for (int k : chain.pieces) {
        result->pieces[k].plane = chain.plane;
        result->pieces[k].confidence = Confidence(decided.basis);
      }
    }
    result->groups.push_back(std::move(decided));
  }
  PlaceDeferred(c, shapes, reach, result);
}

}  // namespace monosl::stripe
