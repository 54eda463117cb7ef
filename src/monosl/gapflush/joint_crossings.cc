#include "monosl/gapflush/joint_crossings.h"

#include <algorithm>
#include <cmath>
#include <optional>

#include <opencv2/imgproc.hpp>

#include "monosl/core/statistics.h"
#include "monosl/triangulate/triangulate.h"

namespace monosl::gapflush {
namespace {

constexpr double kMergeGapMm = 0.6;   // pieces closer than this along the stripe …
constexpr double kMergeStepMm = 0.3;  // … and at the same depth within this, are one run
constexpr double kBehindGapMm = 1.0;  // a run this much deeper than the panels either side is seen through the gap
constexpr double kHiddenShare = 0.5;  // a break is hidden when this share of its image path is clipped
constexpr int kClippedMinPixels = 50;  // the frame's top value held by fewer pixels is not clipping

struct Run {
  std::vector<ProfilePoint> points;
  Eigen::Vector2d first_end_px, last_end_px;  // image ends at the run's start and finish
  double x0() const { return points.front().laser.x(); }
  double x1() const { return points.back().laser.x(); }
};

// The plane's stripe pieces as runs of triangulated points, ordered along laser X.
std::vector<Run> PieceRuns(const Triangulator& triangulator, const stripe::StripeResult& stripes, int plane) {
  std::vector<Run> pieces;
  for (const stripe::StripePiece& piece : stripes.pieces) {
    if (piece.plane != plane) continue;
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
    pieces.push_back(std::move(run));
  }
  std::sort(pieces.begin(), pieces.end(), [](const Run& a, const Run& b) { return a.x0() < b.x0(); });
  return pieces;
}

// True when most of the image path from `from` to `to` (its ends left out)
// runs over clipped pixels (`near_clipped`: the clipped mask grown by a pixel,
// for a band's soft rim).
bool HiddenByClipping(const cv::Mat& near_clipped, const Eigen::Vector2d& from, const Eigen::Vector2d& to) {
  if (near_clipped.empty()) return false;
  const int samples = static_cast<int>(std::ceil((to - from).norm()));
  if (samples < 2) return false;
  int clipped = 0, inside = 0;
  for (int k = 1; k < samples; ++k) {
    const Eigen::Vector2d p = from + (to - from) * (static_cast<double>(k) / samples);
    const int x = static_cast<int>(std::lround(p.x())), y = static_cast<int>(std::lround(p.y()));
    if (x < 0 || y < 0 || x >= near_clipped.cols || y >= near_clipped.rows) continue;
    ++inside;
    clipped += near_clipped.at<uint8_t>(y, x) != 0;
  }
  return inside > 0 && clipped >= kHiddenShare * inside;
}

// Runs joined across small breaks at one depth, and across breaks hidden by
// clipped pixels; of those, the ones long enough to be a panel, without what
// is seen through the gap (deeper than the panels on both sides of it).
// `hidden` counts the hidden breaks bridged.
std::vector<Run> PanelRuns(std::vector<Run> pieces, double min_panel_length_mm, const cv::Mat& near_clipped, int* hidden) {
  std::vector<Run> merged;
  for (Run& piece : pieces) {
    if (!merged.empty()) {
      Run& last = merged.back();
      const ProfilePoint& a = last.points.back();
      const ProfilePoint& b = piece.points.front();
      const bool dropout = b.laser.x() - a.laser.x() < kMergeGapMm && b.laser.x() > a.laser.x() - kMergeGapMm &&
                           std::abs(b.laser.z() - a.laser.z()) < kMergeStepMm;
      const bool covered = !dropout && b.laser.x() > a.laser.x() && HiddenByClipping(near_clipped, last.last_end_px, piece.first_end_px);
      if (covered) ++*hidden;
      if (dropout || covered) {
        last.points.insert(last.points.end(), piece.points.begin(), piece.points.end());
        last.last_end_px = piece.last_end_px;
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

// The centre of each plane's widest break between two runs (planes without a break give none).
std::vector<double> WidestBreakCentres(const std::vector<std::vector<Run>>& runs) {
  std::vector<double> centres;
  for (const auto& plane_runs : runs) {
    double widest = -1, centre = 0;
    for (size_t k = 1; k < plane_runs.size(); ++k) {
      const double gap = plane_runs[k].x0() - plane_runs[k - 1].x1();
      if (gap > widest) {
        widest = gap;
        centre = 0.5 * (plane_runs[k].x0() + plane_runs[k - 1].x1());
      }
    }
    if (widest >= 0) centres.push_back(centre);
  }
  return centres;
}

// The plane's break nearest the joint as the two panels' profiles; none when the plane has no break.
std::optional<JointCrossing> CrossingNear(const std::vector<Run>& plane_runs, int plane, double joint_x, ReferenceSide reference) {
  int best = -1;
  double best_distance = 1e300;
  for (size_t k = 1; k < plane_runs.size(); ++k) {
    const double centre = 0.5 * (plane_runs[k].x0() + plane_runs[k - 1].x1());
    if (std::abs(centre - joint_x) < best_distance) {
      best_distance = std::abs(centre - joint_x);
      best = static_cast<int>(k);
    }
  }
  if (best < 0) return std::nullopt;
  const Run& left = plane_runs[best - 1];
  const Run& right = plane_runs[best];
  JointCrossing c;
  c.plane = plane;
  PanelProfile l{left.points, left.last_end_px}, r{right.points, right.first_end_px};
  c.reference = reference == ReferenceSide::kLeft ? l : r;
  c.measured = reference == ReferenceSide::kLeft ? r : l;
  return c;
}

}  // namespace

cv::Mat ClippedPixels(const cv::Mat& image) {
  if (image.empty()) return {};
  const cv::Mat whole = image.isContinuous() ? image : image.clone();
  cv::Mat top = whole.reshape(1, whole.rows * whole.cols);  // one row per pixel, one column per channel
  cv::reduce(top, top, 1, cv::REDUCE_MAX);
  top = top.reshape(1, image.rows);
  double peak = 0;
  cv::minMaxLoc(top, nullptr, &peak);
  cv::Mat clipped = top >= peak;
  if (peak <= 0 || cv::countNonZero(clipped) < kClippedMinPixels) return {};
  return clipped;
}

std::vector<JointCrossing> FindJointCrossings(const Sensor& sensor, const stripe::StripeResult& stripes,
                                              const GapFlushOptions& options, const cv::Mat& clipped, std::string* reason) {
  const Triangulator triangulator(sensor);
  cv::Mat near_clipped;
  if (!clipped.empty()) cv::dilate(clipped, near_clipped, cv::Mat::ones(3, 3, CV_8U));
  // Long runs per plane, in stripe order.
  std::vector<std::vector<Run>> runs(sensor.plane_count());
  int planes_with_stripes = 0, hidden = 0;
  for (int plane = 0; plane < sensor.plane_count(); ++plane) {
    std::vector<Run> pieces = PieceRuns(triangulator, stripes, plane);
    if (!pieces.empty()) ++planes_with_stripes;
    runs[plane] = PanelRuns(std::move(pieces), options.min_panel_length_mm, near_clipped, &hidden);
  }
  if (planes_with_stripes == 0) {
    *reason = stripes.reason.empty() ? "no laser stripe on any plane" : stripes.reason;
    return {};
  }

  // The joint: a break between two panels. Per plane the widest break gives
  // a first estimate; the median over the planes picks each plane's break.
  const std::vector<double> widest_centres = WidestBreakCentres(runs);
  if (widest_centres.empty()) {
    *reason = "no joint found: no laser stripe breaks between two panels at least " +
              std::to_string(options.min_panel_length_mm).substr(0, 4) + " mm long";
    if (hidden > 0) {
      *reason += " (" + std::to_string(hidden) + " break(s) lie under clipped pixels, a lamp or a glint in the paint: not a joint)";
    }
    return {};
  }
  const double joint_x = Median(widest_centres);

  std::vector<JointCrossing> crossings;
  for (int plane = 0; plane < sensor.plane_count(); ++plane) {
    if (auto c = CrossingNear(runs[plane], plane, joint_x, options.reference)) crossings.push_back(std::move(*c));
  }
  if (crossings.empty()) *reason = "no joint found on any laser stripe";
  return crossings;
}

}  // namespace monosl::gapflush
