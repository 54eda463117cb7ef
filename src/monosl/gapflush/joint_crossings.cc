#include "monosl/gapflush/joint_crossings.h"

#include <algorithm>
#include <cmath>

#include <opencv2/core.hpp>

#include "monosl/core/statistics.h"
#include "monosl/triangulate/triangulate.h"

namespace monosl::gapflush {
namespace {

constexpr double kMergeGapMm = 0.6;   // pieces closer than this along the stripe …
constexpr double kMergeStepMm = 0.3;  // … and at the same depth within this, are one run
constexpr double kBehindGapMm = 1.0;  // a run this much deeper than the panels either side is seen through the gap
constexpr double kHiddenShare = 0.5;  // a break is hidden when this share of its image path is clipped
constexpr double kEdgeRunOnMm = 0.5;  // a sharp edge's light runs on at most this far past the stripe's traced end
constexpr size_t kSpanPoints = 10;    // points near a run's end that measure what a pixel spans there
// A piece wider than this × its line's width (+ slack) is not its light: the stripe extractor's
// rule for the pieces of a frame (stripe/pieces.cc), here for the pieces of one laser line.
constexpr double kWiderThanItsLine = 2.5, kWidthSlackPx = 0.5;

struct Run {
  std::vector<ProfilePoint> points;
  Eigen::Vector2d first_end_px, last_end_px;  // image ends at the run's start and finish
  double first_run_on_mm = 0, last_run_on_mm = 0;  // how far the stripe's light goes on past them (StripePiece::light_runs_on_px)
  double x0() const { return points.front().laser.x(); }
  double x1() const { return points.back().laser.x(); }
};

// The width of a plane's stripe: the median of its pieces' widths, each piece counted once per point.
double LineWidth(const stripe::StripeResult& stripes, int plane) {
  std::vector<double> widths;
  for (const stripe::StripePiece& piece : stripes.pieces) {
    if (piece.plane == plane) widths.insert(widths.end(), piece.points.size(), piece.mean_width);
  }
  return widths.empty() ? NAN : Median(std::move(widths));
}

// The plane's stripe pieces as runs of triangulated points, ordered along laser
// X. A laser line keeps its width along a panel: a piece far wider than the
// rest of its line (a bright structure of the scene in the line's band) is
// left out.
std::vector<Run> PieceRuns(const Triangulator& triangulator, const stripe::StripeResult& stripes, int plane) {
  std::vector<Run> pieces;
  const double width = LineWidth(stripes, plane);
  for (const stripe::StripePiece& piece : stripes.pieces) {
    if (piece.plane != plane || piece.mean_width > kWiderThanItsLine * width + kWidthSlackPx) continue;
    Run run;
    for (const stripe::StripePoint& p : piece.points) {
      const TriangulatedPoint t = triangulator.Triangulate(p.pixel, plane);
      if (t.ok) run.points.push_back({t.laser, p.pixel, p.saturated});
    }
    if (run.points.size() < 2) continue;
    if (run.points.front().laser.x() > run.points.back().laser.x()) std::reverse(run.points.begin(), run.points.end());
    // ends[0] is the piece's start along the image: map the ends to the run's order.
    const bool same_order = (piece.ends[0] - run.points.front().pixel).norm() <= (piece.ends[1] - run.points.front().pixel).norm();
    run.first_end_px = same_order ? piece.ends[0] : piece.ends[1];
    run.last_end_px = same_order ? piece.ends[1] : piece.ends[0];
    // What a pixel spans along the stripe at each end, from the run's own points.
    auto span = [&](size_t from, size_t to) {
      const double px = (run.points[to].pixel - run.points[from].pixel).norm();
      return px > 0 ? (run.points[to].laser - run.points[from].laser).norm() / px : 0.0;
    };
    const size_t n = run.points.size(), reach = std::min<size_t>(n - 1, kSpanPoints);
    run.first_run_on_mm = piece.light_runs_on_px[same_order ? 0 : 1] * span(0, reach);
    run.last_run_on_mm = piece.light_runs_on_px[same_order ? 1 : 0] * span(n - 1 - reach, n - 1);
    pieces.push_back(std::move(run));
  }
  std::sort(pieces.begin(), pieces.end(), [](const Run& a, const Run& b) { return a.x0() < b.x0(); });
  return pieces;
}

// The frame's clipped pixels, looked up only where a break runs (a whole-frame
// mask would cost every measurement a pass over the image). The level is
// found on first use.
class ClippedPixels {
 public:
  explicit ClippedPixels(const cv::Mat& frame) : frame_(frame) {}

  // True when most of the image path from `from` to `to` (its ends left out)
  // runs over clipped pixels or beside them (a band's soft rim).
  bool Hide(const Eigen::Vector2d& from, const Eigen::Vector2d& to) {
    if (frame_.empty() || (frame_.depth() != CV_8U && frame_.depth() != CV_16U)) return false;
    const int samples = static_cast<int>(std::ceil((to - from).norm()));
    if (samples < 2) return false;
    int clipped = 0, inside = 0;
    for (int k = 1; k < samples; ++k) {
      const Eigen::Vector2d p = from + (to - from) * (static_cast<double>(k) / samples);
      const int x = static_cast<int>(std::lround(p.x())), y = static_cast<int>(std::lround(p.y()));
      if (x < 0 || y < 0 || x >= frame_.cols || y >= frame_.rows) continue;
      ++inside;
      clipped += NearClipped(x, y);
    }
    return inside > 0 && clipped >= kHiddenShare * inside;
  }

 private:
  bool NearClipped(int x, int y) {
    const double level = Level();
    const int channels = frame_.channels();
    for (int j = std::max(0, y - 1); j <= std::min(frame_.rows - 1, y + 1); ++j) {
      for (int i = std::max(0, x - 1) * channels; i < (std::min(frame_.cols - 1, x + 1) + 1) * channels; ++i) {
        const double v = frame_.depth() == CV_8U ? frame_.ptr<uint8_t>(j)[i] : frame_.ptr<uint16_t>(j)[i];
        if (v >= level) return true;
      }
    }
    return false;
  }
  double Level() {
    if (level_ < 0) {
      level_ = 255;
      if (frame_.depth() == CV_16U) cv::minMaxLoc(frame_.reshape(1), nullptr, &level_);
    }
    return level_;
  }

  const cv::Mat& frame_;
  double level_ = -1;
};

// Runs joined across small breaks at one depth, across breaks hidden by
// clipped pixels, and across breaks the stripe's light runs into from both
// sides (the tracing lost it, the surface goes on); of those, the ones long
// enough to be a panel, without what is seen through the gap (deeper than
// the panels on both sides of it). `hidden` counts the hidden breaks bridged.
std::vector<Run> PanelRuns(std::vector<Run> pieces, double min_panel_length_mm, double edge_run_on_mm, ClippedPixels* clipped,
                           int* hidden) {
  std::vector<Run> merged;
  for (Run& piece : pieces) {
    if (!merged.empty()) {
      Run& last = merged.back();
      const ProfilePoint& a = last.points.back();
      const ProfilePoint& b = piece.points.front();
      const bool small_step = b.laser.x() - a.laser.x() < kMergeGapMm && b.laser.x() > a.laser.x() - kMergeGapMm &&
                              std::abs(b.laser.z() - a.laser.z()) < kMergeStepMm;
      const bool lit_across = last.last_run_on_mm > edge_run_on_mm && piece.first_run_on_mm > edge_run_on_mm &&
                              b.laser.x() > a.laser.x() - kMergeGapMm;
      const bool covered = !small_step && !lit_across && b.laser.x() > a.laser.x() &&
                           clipped->Hide(last.last_end_px, piece.first_end_px);
      if (covered) ++*hidden;
      if (small_step || lit_across || covered) {
        last.points.insert(last.points.end(), piece.points.begin(), piece.points.end());
        last.last_end_px = piece.last_end_px;
        last.last_run_on_mm = piece.last_run_on_mm;
        continue;
      }
    }
    merged.push_back(std::move(piece));
  }
  std::vector<Run> long_runs;
  for (Run& r : merged) {
    if (r.x1() - r.x0() >= min_panel_length_mm) long_runs.push_back(std::move(r));
  }
  for (size_t k = 1; k + 1 < long_runs.size();) {
    const double depth = long_runs[k].points[long_runs[k].points.size() / 2].laser.z();
    const double left = long_runs[k - 1].points.back().laser.z(), right = long_runs[k + 1].points.front().laser.z();
    if (depth > std::max(left, right) + kBehindGapMm) {
      long_runs.erase(long_runs.begin() + k);
    } else {
      ++k;
    }
  }
  return long_runs;
}

// A break between two runs of a plane's stripe where the joint may be: the
// stripe's light ends on both sides of it.
struct Break {
  int right = 0;                    // the run after it (the one before is right − 1)
  Eigen::Vector2d centre{0, 0};     // laser X, Y of its middle
  double width = 0;                 // along laser X
};

std::vector<Break> JointBreaks(const std::vector<Run>& plane_runs, double edge_run_on_mm) {
  std::vector<Break> breaks;
  for (size_t k = 1; k < plane_runs.size(); ++k) {
    const Run& left = plane_runs[k - 1];
    const Run& right = plane_runs[k];
    // The light goes on past an end further than an edge lets it: the panel does not end there.
    if (left.last_run_on_mm > edge_run_on_mm || right.first_run_on_mm > edge_run_on_mm) continue;
    const Eigen::Vector3d middle = 0.5 * (left.points.back().laser + right.points.front().laser);
    breaks.push_back({static_cast<int>(k), middle.head<2>(), right.x0() - left.x1()});
  }
  return breaks;
}

// Distance of a point from the line through two others (laser X, Y).
double DistanceFromLine(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const Eigen::Vector2d d = b - a;
  if (d.norm() < 1e-9) return (p - a).norm();
  return std::abs(d.x() * (p - a).y() - d.y() * (p - a).x()) / d.norm();
}

// Per plane, the break that is the joint, or −1. A joint is straight across
// the stripes and has one gap: with three planes or more, the line through
// two planes' breaks of one width that the most other planes' breaks of that
// width lie on (both within a quarter of the narrower break's width, 1 mm at
// least; of lines held by as many, the one through the widest breaks), and
// on each plane the break nearest it if it lies on it; a plane
// whose breaks all lie off it does not cross the joint the others show. With
// fewer, or when no line holds three, per plane the break nearest the median
// of the planes' widest breaks.
std::vector<int> ChooseJointBreaks(const std::vector<std::vector<Break>>& breaks) {
  std::vector<int> chosen(breaks.size(), -1);
  auto nearest = [&](size_t plane, auto distance) {
    int best = -1;
    double best_distance = 1e300;
    for (size_t i = 0; i < breaks[plane].size(); ++i) {
      const double d = distance(breaks[plane][i]);
      if (d < best_distance) {
        best_distance = d;
        best = static_cast<int>(i);
      }
    }
    return std::make_pair(best, best_distance);
  };
  int planes_with_breaks = 0;
  for (const auto& b : breaks) planes_with_breaks += !b.empty();
  if (planes_with_breaks >= 3) {
    int best_support = 0;
    double best_residual = 1e300, best_width = 0;
    std::vector<int> best_choice;
    for (size_t p = 0; p < breaks.size(); ++p) {
      for (size_t q = p + 1; q < breaks.size(); ++q) {
        for (const Break& a : breaks[p]) {
          for (const Break& b : breaks[q]) {
            const double tolerance = std::max(1.0, 0.25 * std::min(a.width, b.width));
            const double width = 0.5 * (a.width + b.width);
            if (std::abs(a.width - b.width) > tolerance) continue;
            std::vector<int> choice(breaks.size(), -1);
            int support = 0;
            double residual = 0;
            for (size_t r = 0; r < breaks.size(); ++r) {
              const auto [i, d] = nearest(r, [&](const Break& c) {
                return std::abs(c.width - width) <= tolerance ? DistanceFromLine(c.centre, a.centre, b.centre) : 1e300;
              });
              if (i < 0 || d > tolerance) continue;
              choice[r] = i;
              ++support;
              residual += d;
            }
            // Of lines held by as many stripes, the one through the widest breaks (a narrow cut by glare
            // can line up too), then the straightest.
            const bool wider = width > best_width + tolerance, as_wide = width >= best_width - tolerance;
            if (support > best_support || (support == best_support && (wider || (as_wide && residual < best_residual)))) {
              best_support = support;
              best_residual = residual;
              best_width = width;
              best_choice = choice;
            }
          }
        }
      }
    }
    if (best_support >= 3) return best_choice;
  }
  std::vector<double> widest;
  for (const auto& plane_breaks : breaks) {
    const Break* w = nullptr;
    for (const Break& b : plane_breaks)
      if (!w || b.width > w->width) w = &b;
    if (w) widest.push_back(w->centre.x());
  }
  if (widest.empty()) return chosen;
  const double joint_x = Median(widest);
  for (size_t p = 0; p < breaks.size(); ++p) chosen[p] = nearest(p, [&](const Break& c) { return std::abs(c.centre.x() - joint_x); }).first;
  return chosen;
}

// The two panels' profiles either side of a plane's break.
JointCrossing CrossingAt(const std::vector<Run>& plane_runs, int plane, const Break& at, ReferenceSide reference) {
  const Run& left = plane_runs[at.right - 1];
  const Run& right = plane_runs[at.right];
  JointCrossing c;
  c.plane = plane;
  PanelProfile l{left.points, left.last_end_px}, r{right.points, right.first_end_px};
  c.reference = reference == ReferenceSide::kLeft ? l : r;
  c.measured = reference == ReferenceSide::kLeft ? r : l;
  return c;
}

}  // namespace

std::vector<JointCrossing> FindJointCrossings(const Sensor& sensor, const stripe::StripeResult& stripes,
                                              const GapFlushOptions& options, const cv::Mat& frame, std::string* reason) {
  const Triangulator triangulator(sensor);
  ClippedPixels clipped(frame);
  // How far a panel edge's light may run on past the stripe's traced end: over the rounding of a rounded edge.
  const double edge_run_on_mm = kEdgeRunOnMm + (options.edge == EdgeModel::kRadius ? options.edge_radius_mm : 0.0);
  // Long runs per plane, in stripe order.
  std::vector<std::vector<Run>> runs(sensor.plane_count());
  int planes_with_stripes = 0, hidden = 0;
  for (int plane = 0; plane < sensor.plane_count(); ++plane) {
    std::vector<Run> pieces = PieceRuns(triangulator, stripes, plane);
    if (!pieces.empty()) ++planes_with_stripes;
    runs[plane] = PanelRuns(std::move(pieces), options.min_panel_length_mm, edge_run_on_mm, &clipped, &hidden);
  }
  if (planes_with_stripes == 0) {
    *reason = stripes.reason.empty() ? "no laser stripe on any plane" : stripes.reason;
    return {};
  }

  // The joint: a break between two panels where the stripe's light ends on both sides.
  std::vector<std::vector<Break>> breaks(sensor.plane_count());
  bool any_break = false, any_lit_break = false;
  for (int plane = 0; plane < sensor.plane_count(); ++plane) {
    breaks[plane] = JointBreaks(runs[plane], edge_run_on_mm);
    any_break = any_break || !breaks[plane].empty();
    any_lit_break = any_lit_break || runs[plane].size() > breaks[plane].size() + 1;
  }
  if (!any_break) {
    *reason = "no joint found: no laser stripe breaks between two panels at least " +
              std::to_string(options.min_panel_length_mm).substr(0, 4) + " mm long" +
              (any_lit_break ? " where its light ends (the light runs on past where the stripe was lost)" : "");
    if (hidden > 0) {
      *reason += " (" + std::to_string(hidden) + " break(s) lie under clipped pixels, a lamp or a glint in the paint: not a joint)";
    }
    return {};
  }
  const std::vector<int> chosen = ChooseJointBreaks(breaks);
  std::vector<JointCrossing> crossings;
  for (int plane = 0; plane < sensor.plane_count(); ++plane) {
    if (chosen[plane] >= 0) crossings.push_back(CrossingAt(runs[plane], plane, breaks[plane][chosen[plane]], options.reference));
  }
  if (crossings.empty()) *reason = "no joint found on any laser stripe";
  return crossings;
}

}  // namespace monosl::gapflush
