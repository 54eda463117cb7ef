#include "monosl/stripe/linking.h"

#include <algorithm>
#include <cmath>

namespace monosl::stripe {
namespace {

struct Track {
  std::vector<Centre> points;
  int last_column = 0;
  double Predict(int column) const {
    const size_t n = points.size();
    const Centre& last = points.back();
    if (n < 3) return last.y;
    const Centre& earlier = points[n - std::min<size_t>(n, 6)];
    const double dx = last.x - earlier.x;
    const double slope = dx > 0 ? (last.y - earlier.y) / dx : 0.0;
    return last.y + slope * (column - last.x);
  }
};

}  // namespace

std::vector<std::vector<Centre>> LinkCentres(const std::vector<Candidate>& candidates, const StripeOptions& options) {
  std::vector<std::vector<Centre>> pieces;
  std::vector<Track> active;
  struct Pair {
    double distance;
    int track, candidate;
  };
  std::vector<Pair> pairs;
  std::vector<char> taken_track, taken_candidate;
  for (size_t begin = 0; begin < candidates.size();) {
    const int column = candidates[begin].column;
    size_t end = begin;
    while (end < candidates.size() && candidates[end].column == column) ++end;

    // Close tracks whose break has grown too long.
    for (size_t t = 0; t < active.size();) {
      if (column - active[t].last_column - 1 > options.max_dropout_px) {
        pieces.push_back(std::move(active[t].points));
        active.erase(active.begin() + t);
      } else {
        ++t;
      }
    }
    // Greedy matching of this column's centres to tracks, closest first.
    pairs.clear();
    for (size_t t = 0; t < active.size(); ++t) {
      const double predicted = active[t].Predict(column);
      const int gap = column - active[t].last_column - 1;
      const double tolerance = options.max_jump_px * (1.0 + 0.1 * gap);
      for (size_t c = begin; c < end; ++c) {
        const double d = std::abs(candidates[c].centre.y - predicted);
        if (d <= tolerance) pairs.push_back({d, static_cast<int>(t), static_cast<int>(c)});
      }
    }
    std::sort(pairs.begin(), pairs.end(), [](const Pair& a, const Pair& b) { return a.distance < b.distance; });
    taken_track.assign(active.size(), 0);
    taken_candidate.assign(end - begin, 0);
    for (const Pair& p : pairs) {
      if (taken_track[p.track] || taken_candidate[p.candidate - begin]) continue;
      taken_track[p.track] = 1;
      taken_candidate[p.candidate - begin] = 1;
      active[p.track].points.push_back(candidates[p.candidate].centre);
      active[p.track].last_column = column;
    }
    for (size_t c = begin; c < end; ++c) {
      if (taken_candidate[c - begin]) continue;
      Track track;
      track.points.push_back(candidates[c].centre);
      track.last_column = column;
      active.push_back(std::move(track));
    }
    begin = end;
  }
  for (Track& t : active) pieces.push_back(std::move(t.points));
  return pieces;
}

}  // namespace monosl::stripe
