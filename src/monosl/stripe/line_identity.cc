#include "monosl/stripe/line_identity.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <string>

#include "monosl/core/statistics.h"
#include "monosl/stripe/chains.h"
#include "monosl/stripe/identity_bend.h"
#include "monosl/stripe/identity_clusters.h"
#include "monosl/stripe/identity_linking.h"
#include "monosl/stripe/identity_shapes.h"
#include "monosl/stripe/identity_tuning.h"

namespace monosl::stripe {

using namespace identity;  // the steps of the decision, each in its identity_*.cc

namespace {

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

}  // namespace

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
