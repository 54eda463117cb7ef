#include "monosl/stripe/line_assignment.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <set>

#include "monosl/triangulate/triangulate.h"

namespace monosl::stripe {
namespace {

constexpr int kSamples = 16;                 // points of a piece tested against each plane
constexpr double kCandidateFraction = 0.75;  // share of them that must lie in range
constexpr double kMinOverlapPx = 12.0;       // pieces sharing fewer columns do not constrain each other
constexpr long kSearchNodes = 200000;        // bound on the assignment search

struct PieceInfo {
  double along0 = 0, along1 = 0;  // extent along the stripes
  double strength = 0;            // stripe light it carries
};

double Along(const Eigen::Vector2d& p, bool across) { return across ? p.x() : p.y(); }
double AcrossOf(const Eigen::Vector2d& p, bool across) { return across ? p.y() : p.x(); }

double Overlap(const PieceInfo& a, const PieceInfo& b) {
  return std::min(a.along1, b.along1) - std::max(a.along0, b.along0);
}

// Position across the stripes of a piece where it overlaps another (mean over shared range).
double AcrossWithin(const StripePiece& piece, double from, double to, bool across) {
  double sum = 0;
  int n = 0;
  for (const StripePoint& p : piece.points) {
    const double a = Along(p.pixel, across);
    if (a >= from && a <= to) {
      sum += AcrossOf(p.pixel, across);
      ++n;
    }
  }
  return n ? sum / n : NAN;
}

}  // namespace

AssignmentOutcome AssignPlanes(const Sensor& sensor, const StripeOptions& options, std::vector<StripePiece>* pieces) {
  AssignmentOutcome outcome;
  const bool across = sensor.stripe_direction() == StripeDirection::kAcross;
  const Triangulator triangulator(sensor);
  double z_min, z_max;
  if (sensor.working_range()) {
    const double span = sensor.working_range()->max_mm - sensor.working_range()->min_mm;
    z_min = sensor.working_range()->min_mm - options.range_margin * span;
    z_max = sensor.working_range()->max_mm + options.range_margin * span;
  } else {
    z_min = 0.5 * sensor.nominal_distance_mm();
    z_max = 2.0 * sensor.nominal_distance_mm();
  }

  const int planes = sensor.plane_count();
  std::vector<PieceInfo> info(pieces->size());
  for (size_t k = 0; k < pieces->size(); ++k) {
    StripePiece& piece = (*pieces)[k];
    PieceInfo& pi = info[k];
    pi.along0 = Along(piece.ends[0], across);
    pi.along1 = Along(piece.ends[1], across);
    if (pi.along0 > pi.along1) std::swap(pi.along0, pi.along1);
    pi.strength = piece.mean_intensity * piece.points.size();
    piece.candidate_planes.clear();
    const size_t n = piece.points.size();
    for (int plane = 0; plane < planes; ++plane) {
      int inside = 0, tested = 0;
      for (int s = 0; s < kSamples; ++s) {
        const size_t index = n == 1 ? 0 : s * (n - 1) / (kSamples - 1);
        const TriangulatedPoint p = triangulator.Triangulate(piece.points[index].pixel, plane);
        ++tested;
        if (p.ok && p.laser.z() >= z_min && p.laser.z() <= z_max) ++inside;
      }
      if (inside >= kCandidateFraction * tested) piece.candidate_planes.push_back(plane);
    }
  }

  // The lines keep their order across the image (thesis 5.3.2: sorted by y):
  // for pieces sharing columns, the one nearer the top has the lower plane.
  // Among all assignments that respect this, the one that explains the most
  // stripe light wins; a piece whose plane differs between equally good
  // assignments is ambiguous. Pieces may stay unassigned (reflections, glints).
  const size_t count = pieces->size();
  std::vector<std::vector<int>> above(count);  // above[k]: pieces overlapping k and nearer the top
  std::vector<std::vector<int>> below(count);
  for (size_t k = 0; k < count; ++k) {
    for (size_t j = 0; j < count; ++j) {
      if (j == k || Overlap(info[k], info[j]) < kMinOverlapPx) continue;
      const double from = std::max(info[k].along0, info[j].along0), to = std::min(info[k].along1, info[j].along1);
      const double mine = AcrossWithin((*pieces)[k], from, to, across), theirs = AcrossWithin((*pieces)[j], from, to, across);
      if (std::isnan(mine) || std::isnan(theirs)) continue;
      (theirs < mine ? above : below)[k].push_back(static_cast<int>(j));
    }
  }
  std::vector<int> order;  // strongest first, so the bound prunes early
  for (size_t k = 0; k < count; ++k) {
    if (!(*pieces)[k].candidate_planes.empty()) order.push_back(static_cast<int>(k));
  }
  std::sort(order.begin(), order.end(), [&](int a, int b) { return info[a].strength > info[b].strength; });
  std::vector<double> remaining(order.size() + 1, 0.0);
  for (size_t i = order.size(); i-- > 0;) remaining[i] = remaining[i + 1] + info[order[i]].strength;

  std::vector<int> plane_of(count, -1), best_plane(count, -1);
  std::vector<std::set<int>> optimal_planes(count);  // planes each piece takes in the best assignments
  double best = -1.0;
  long nodes = 0;
  const double tie = 1e-6;
  std::function<void(size_t, double)> search = [&](size_t i, double score) {
    if (++nodes > kSearchNodes) return;
    if (score + remaining[i] < best - tie) return;
    if (i == order.size()) {
      if (score > best + tie) {
        best = score;
        for (auto& s : optimal_planes) s.clear();
      }
      for (size_t k = 0; k < count; ++k) optimal_planes[k].insert(plane_of[k]);
      return;
    }
    const int k = order[i];
    for (int p : (*pieces)[k].candidate_planes) {
      bool ok = true;
      for (int j : above[k]) ok = ok && (plane_of[j] < 0 || plane_of[j] < p);
      for (int j : below[k]) ok = ok && (plane_of[j] < 0 || plane_of[j] > p);
      if (!ok) continue;
      plane_of[k] = p;
      search(i + 1, score + info[k].strength);
      plane_of[k] = -1;
    }
    search(i + 1, score);  // or leave it unassigned
  };
  search(0, 0.0);
  const bool exhaustive = nodes <= kSearchNodes;

  for (size_t k = 0; k < count; ++k) {
    StripePiece& piece = (*pieces)[k];
    piece.plane = -1;
    piece.confidence = 0.0;
    if (piece.candidate_planes.empty() || !exhaustive) continue;
    const std::set<int>& planes_taken = optimal_planes[k];
    if (planes_taken.size() == 1 && *planes_taken.begin() >= 0) {
      piece.plane = *planes_taken.begin();
      piece.confidence = piece.candidate_planes.size() == 1 ? 1.0 : 0.9;
    } else if (planes_taken.size() > 1 && piece.points.size() >= 30) {
      outcome.ambiguous = true;
      outcome.reason = "a stripe piece could belong to laser planes";
      for (int p : planes_taken) {
        if (p >= 0) outcome.reason.append(" ").append(std::to_string(p));
      }
      outcome.reason += " and the order of the lines does not decide";
    }
  }
  if (!exhaustive) {
    outcome.ambiguous = true;
    outcome.reason = "too many stripe pieces to decide their laser lines (" + std::to_string(count) + ")";
  }
  return outcome;
}

}  // namespace monosl::stripe
