#include "monosl/circles/ccda.h"

#include <opencv2/imgproc.hpp>
#include <algorithm>
#include <cmath>

#include "monosl/circles/circle_geometry.h"
#include "monosl/circles/radial_refinement.h"
#include "monosl/core/edge_points.h"
#include "monosl/core/error.h"
#include "monosl/core/grey_image.h"
#include "monosl/core/option_check.h"
#include "monosl/core/units.h"

namespace monosl::circles {
namespace {

constexpr double kArcRmsShare = 0.04;     // an arc may stray this share of its radius from its circle

struct Candidate {
  Circle circle;
  double alpha = 0;
  std::vector<Eigen::Vector2d> points;  // the contour pixels it came from
};

// Candidates from arcs of one round object (an arc each side of a
// highlight, an occluder, a slightly elliptical rim) are joined.
bool SameObject(const Circle& a, const Circle& b) {
  const double r = std::min(a.radius, b.radius);
  return (a.centre - b.centre).norm() < 0.25 * r && std::abs(a.radius - b.radius) < 0.2 * r;
}

bool SameCircle(const Circle& a, const Circle& b) {
  const double tolerance = std::max(2.0, 0.15 * std::min(a.radius, b.radius));
  return (a.centre - b.centre).norm() < tolerance && std::abs(a.radius - b.radius) < tolerance;
}

// Thesis eq. 3-17, 3-18: the share of the candidate's midpoint-circle
// pixels that are edge pixels (within a pixel), over those inside the image.
double Reinforcement(const Circle& c, const cv::Mat& edges_near) {
  int inside = 0, hits = 0;
  for (const Eigen::Vector2i& p : MidpointCircle(c.centre, c.radius)) {
    if (p.x() < 0 || p.y() < 0 || p.x() >= edges_near.cols || p.y() >= edges_near.rows) continue;
    ++inside;
    hits += edges_near.at<uint8_t>(p.y(), p.x()) != 0;
  }
  return inside > 0 ? static_cast<double>(hits) / inside : 0.0;
}

// Arcs of a contour: runs of Douglas–Peucker segments that keep turning the
// same way, each turn gentler than `max_turn`. Returns [first, last] point
// index pairs (last may pass the end: indices are taken modulo the size).
std::vector<std::pair<int, int>> Arcs(const std::vector<Eigen::Vector2d>& points, const std::vector<int>& vertices,
                                      double max_turn_rad) {
  const int m = static_cast<int>(vertices.size()), n = static_cast<int>(points.size());
  std::vector<std::pair<int, int>> arcs;
  if (m < 2) return arcs;
  std::vector<Eigen::Vector2d> chords(m);
  for (int j = 0; j < m; ++j) chords[j] = points[vertices[(j + 1) % m]] - points[vertices[j]];
  // turn[j]: at vertex j + 1, from chord j to chord j + 1.
  std::vector<double> turn(m);
  for (int j = 0; j < m; ++j) {
    const Eigen::Vector2d& a = chords[j];
    const Eigen::Vector2d& b = chords[(j + 1) % m];
    turn[j] = std::atan2(a.x() * b.y() - a.y() * b.x(), a.dot(b));
  }
  // A vertex ends an arc when the turn is sharp or reverses.
  std::vector<bool> split(m, false);
  for (int j = 0; j < m; ++j) {
    const double before = turn[(j + m - 1) % m];
    split[(j + 1) % m] = std::abs(turn[j]) > max_turn_rad || (turn[j] * before < 0);
  }
  int start = -1;
  for (int j = 0; j < m && start < 0; ++j) {
    if (split[j]) start = j;
  }
  if (start < 0) {  // one smooth closed curve
    arcs.push_back({0, n});
    return arcs;
  }
  int arc_start = start;
  for (int step = 1; step <= m; ++step) {
    const int j = (start + step) % m;
    if (!split[j] && step < m) continue;
    const int first = vertices[arc_start], last_vertex = vertices[j];
    const int last = last_vertex > first ? last_vertex : last_vertex + n;
    arcs.push_back({first, last});
    arc_start = j;
  }
  return arcs;
}

// The circle of arc[first, last); an arc that strays from its circle (it
// runs on into another curve) is halved and each half tried, twice over.
template <typename RadiusOk>
void AddArcCandidates(const std::vector<Eigen::Vector2d>& arc, int first, int last, int depth, const CircleOptions& o,
                      const RadiusOk& radius_ok, std::vector<Candidate>* candidates) {
  if (last - first < o.min_arc_points) return;
  const std::vector<Eigen::Vector2d> piece(arc.begin() + first, arc.begin() + last);
  double rms = 0;
  const std::optional<Circle> c = FitCircle(piece, &rms, false);
  if (c && rms <= std::max(o.max_arc_rms_px, kArcRmsShare * c->radius)) {
    if (radius_ok(c->radius)) candidates->push_back({*c, 0, piece});
    return;
  }
  if (depth >= 2) return;
  const int middle = (first + last) / 2;
  AddArcCandidates(arc, first, middle, depth + 1, o, radius_ok, candidates);
  AddArcCandidates(arc, middle, last, depth + 1, o, radius_ok, candidates);
}

}  // namespace

void CircleOptions::Check() const {
  const OptionCheck check("circle options");
  check.Range("min_radius_px", min_radius_px, 2, 1e5, "px");
  check.Rule(max_radius_px == 0 || max_radius_px >= min_radius_px, "max_radius_px", max_radius_px, "0 (automatic) or ≥ min_radius_px");
  check.Range("blur_sigma_px", blur_sigma_px, 0, 10, "px");
  check.Rule(canny_low > 0, "canny_low", canny_low, "positive");
  check.Rule(canny_high >= canny_low, "canny_high", canny_high, "≥ canny_low");
  check.Rule(complete_quotient > 0.5 && complete_quotient <= 1.0, "complete_quotient", complete_quotient, "in (0.5, 1]");
  check.Rule(corner_epsilon_px > 0 && corner_epsilon_px <= 10, "corner_epsilon_px", corner_epsilon_px, "in (0, 10] px");
  check.Rule(max_arc_turn_deg > 0 && max_arc_turn_deg < 180, "max_arc_turn_deg", max_arc_turn_deg, "in (0, 180)°");
  check.Range("min_arc_points", min_arc_points, 5, 1e6);
  check.Range("min_candidate_support", min_candidate_support, 0, 1);
  check.Range("min_score", min_score, 0, 1);
  check.Range("min_arc_share", min_arc_share, 0, 1);
  check.Range("min_axis_ratio", min_axis_ratio, 0, 1);
}

CircleDetector::CircleDetector(CircleOptions options) : options_(options) { options_.Check(); }

namespace {

// The candidates from each edge contour (Algorithms 1–2): a whole circle by
// the isoperimetric quotient, else the circles of its arcs.
template <typename RadiusOk>
std::vector<Candidate> ContourCandidates(const std::vector<std::vector<cv::Point>>& contours, const CircleOptions& o,
                                         const RadiusOk& radius_ok) {
  std::vector<Candidate> candidates;
  std::vector<Eigen::Vector2d> points, arc;
  for (const auto& contour : contours) {
    if (static_cast<int>(contour.size()) < o.min_arc_points) continue;
    // Whole circles: the isoperimetric quotient (Algorithm 2). R = 2S/P
    // for a circle; the thesis's eq. 3-10, R = √(2S/P), is not a length.
    const double area = std::abs(cv::contourArea(contour)), perimeter = cv::arcLength(contour, true);
    if (perimeter > 0 && 4 * M_PI * area / (perimeter * perimeter) >= o.complete_quotient) {
      // The contour's pixel perimeter runs long, so 2S/P comes out a few per
      // cent short; the least-squares circle through the contour does not.
      points.clear();
      for (const cv::Point& p : contour) points.emplace_back(p.x, p.y);
      std::optional<Circle> c = FitCircle(points, nullptr, false);
      if (c && radius_ok(c->radius)) {
        c->complete = true;
        candidates.push_back({*c, 0, points});
      }
      continue;
    }
    // Arcs between high-curvature points, each fitted by a circle.
    points.clear();
    for (const cv::Point& p : contour) points.emplace_back(p.x, p.y);
    const std::vector<int> vertices = DouglasPeuckerClosed(points, o.corner_epsilon_px);
    for (const auto& [first, last] : Arcs(points, vertices, o.max_arc_turn_deg / kDegPerRad)) {
      arc.clear();
      for (int i = first; i <= last && i < first + static_cast<int>(points.size()); ++i) arc.push_back(points[i % points.size()]);
      AddArcCandidates(arc, 0, static_cast<int>(arc.size()), 0, o, radius_ok, &candidates);
    }
  }
  return candidates;
}

// Candidates validated against the edge map (eq. 3-17, 3-18) and those of one
// object joined into one circle through all their contour points.
template <typename RadiusOk>
std::vector<Circle> JoinedCandidates(std::vector<Candidate> candidates, const cv::Mat& edges_near, const CircleOptions& o,
                                     const RadiusOk& radius_ok) {
  // Validation against the edge map, then duplicates merged (best first).
  for (Candidate& c : candidates) c.alpha = Reinforcement(c.circle, edges_near);
  std::sort(candidates.begin(), candidates.end(), [](const Candidate& a, const Candidate& b) { return a.alpha > b.alpha; });
  // Join the candidates of one object (Algorithm 1, step 3): one circle
  // through all their contour points, checked against the edge map again.
  std::vector<Candidate> joined;
  for (Candidate& c : candidates) {
    if (c.alpha < o.min_candidate_support) break;
    const auto same = std::find_if(joined.begin(), joined.end(), [&](const Candidate& j) { return SameObject(j.circle, c.circle); });
    if (same == joined.end()) {
      joined.push_back(std::move(c));
    } else {
      same->points.insert(same->points.end(), c.points.begin(), c.points.end());
      same->circle.complete = same->circle.complete || c.circle.complete;
    }
  }
  std::vector<Circle> unique;
  for (Candidate& j : joined) {
    if (const std::optional<Circle> fit = FitCircle(j.points, nullptr, false)) {
      Circle c = *fit;
      c.complete = j.circle.complete;
      if (radius_ok(c.radius) && Reinforcement(c, edges_near) >= o.min_candidate_support) {
        unique.push_back(c);
        continue;
      }
    }
    unique.push_back(j.circle);
  }
  return unique;
}

}  // namespace

std::vector<Circle> CircleDetector::Detect(const cv::Mat& image, cv::Rect roi) const {
  if (image.empty()) throw Error("circles: the image is empty");
  if ((image.depth() != CV_8U && image.depth() != CV_16U) || (image.channels() != 1 && image.channels() != 3 && image.channels() != 4)) {
    throw Error("circles: images must be 8- or 16-bit, mono or colour");
  }
  roi = roi.area() > 0 ? roi & cv::Rect(0, 0, image.cols, image.rows) : cv::Rect(0, 0, image.cols, image.rows);
  if (roi.width < 8 || roi.height < 8) return {};
  const CircleOptions& o = options_;
  const cv::Mat grey = Grey8(image(roi));
  cv::Mat blurred;
  if (o.blur_sigma_px > 0) {
    // Truncated at ±2σ: half the time of OpenCV's default ±3σ kernel, and the same edges.
    const int size = 2 * static_cast<int>(std::ceil(2 * o.blur_sigma_px)) + 1;
    cv::GaussianBlur(grey, blurred, cv::Size(size, size), o.blur_sigma_px);
  } else {
    blurred = grey;
  }
  // Candidates come from a half-size copy when allowed (a quarter of the
  // pixels to edge-trace); the refinement below works at full size.
  const int scale = o.half_size_candidates && roi.width >= 64 && roi.height >= 64 ? 2 : 1;
  cv::Mat source;
  if (scale == 2) {
    cv::pyrDown(grey, source);
  } else {
    source = blurred;
  }
  cv::Mat edges;
  cv::Canny(source, edges, o.canny_low, o.canny_high, 3, true);
  cv::Mat edges_near;
  cv::dilate(edges, edges_near, cv::Mat());
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(edges, contours, cv::RETR_LIST, cv::CHAIN_APPROX_NONE);
  const double max_radius = (o.max_radius_px > 0 ? o.max_radius_px : 0.5 * std::min(image.cols, image.rows)) / scale;
  const double min_radius = std::max(2.5, o.min_radius_px / scale);
  auto radius_ok = [&](double r) { return r >= min_radius && r <= max_radius; };
  auto full_radius_ok = [&](double r) { return r >= o.min_radius_px && r <= max_radius * scale; };

  std::vector<Circle> unique = JoinedCandidates(ContourCandidates(contours, o, radius_ok), edges_near, o, radius_ok);

  std::vector<Circle> found;
  cv::Mat grey_float;
  if (o.refine) blurred.convertTo(grey_float, CV_32F);
  for (Circle c : unique) {
    c.centre *= scale;
    c.radius *= scale;
    Circle result = c;
    if (o.refine) {
      // A candidate on a circle already refined would only find it again.
      if (std::any_of(found.begin(), found.end(), [&](const Circle& f) { return SameCircle(f, c); })) continue;
      const std::optional<Circle> refined = RefineOnRadialEdges(grey_float, c, 0.6 * o.min_score);
      if (!refined || !full_radius_ok(refined->radius) || refined->score < o.min_score || refined->longest_arc < o.min_arc_share ||
          refined->axis_ratio < o.min_axis_ratio) {
        continue;
      }
      result = *refined;
      result.complete = c.complete;
    } else {
      Circle at_scale = c;
      at_scale.centre /= scale;
      at_scale.radius /= scale;
      result.score = Reinforcement(at_scale, edges_near);
    }
    const auto same = std::find_if(found.begin(), found.end(), [&](const Circle& f) { return SameCircle(f, result); });
    if (same == found.end()) {
      found.push_back(result);
    } else if (result.score > same->score) {
      *same = result;
    }
  }
  for (Circle& c : found) c.centre += Eigen::Vector2d(roi.x, roi.y);
  std::sort(found.begin(), found.end(), [](const Circle& a, const Circle& b) { return a.score > b.score; });
  return found;
}

}  // namespace monosl::circles
