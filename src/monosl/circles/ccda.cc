#include "monosl/circles/ccda.h"

#include <opencv2/core/hal/intrin.hpp>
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
// Edges of texture meet about a quarter of a circle's rays on the rim by
// chance; a circle's rim support must stand kSignificance standard
// deviations above that: on a small rim (few rays) more than min_score.
constexpr double kChanceSupport = 0.25;
constexpr double kSignificance = 3.0;
// Support strung along one arc (small gaps allowed) at least this many times
// longer than itself is an outline seen through texture or shading, every
// other ray; texture edges that meet a circle by chance scatter over it. Such
// a rim needs only min_score.
constexpr double kContinuousArc = 2.0;

double RequiredScore(double min_score, const Circle& refined) {
  if (refined.longest_arc >= kContinuousArc * refined.score) return min_score;
  const double n = RimRayCount(refined.radius);
  return std::max(min_score, kChanceSupport + kSignificance * std::sqrt(kChanceSupport * (1 - kChanceSupport) / n));
}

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

// 8-bit grey, or 8-bit BGR for a colour image (deeper images scaled so that their brightest value is 255).
cv::Mat Eight(const cv::Mat& image) {
  if (image.channels() == 1) return Grey8(image);
  cv::Mat bgr;
  if (image.channels() == 4) {
    cv::cvtColor(image, bgr, cv::COLOR_BGRA2BGR);
  } else {
    bgr = image;
  }
  if (bgr.depth() == CV_8U) return bgr;
  double low, high;
  cv::minMaxLoc(bgr.reshape(1), &low, &high);
  cv::Mat out;
  bgr.convertTo(out, CV_8U, high > 0 ? 255.0 / high : 1.0);
  return out;
}

// Canny's edges (L2 gradient) of an 8-bit grey or BGR image; in colour, each
// pixel's gradient is that of the channel that changes most there.
cv::Mat EdgeMap(const cv::Mat& image, double low, double high) {
  cv::Mat edges;
  if (image.channels() == 1) {
    cv::Canny(image, edges, low, high, 3, true);
    return edges;
  }
  // Per plane: OpenCV's own Canny on three-channel derivatives is several
  // times slower. The buffers stay with the thread: fresh ones cost more in
  // page faults than the filtering itself.
  thread_local cv::Mat planes[3], dx[3], dy[3], gx, gy;
  cv::split(image, planes);
  for (int c = 0; c < 3; ++c) cv::spatialGradient(planes[c], dx[c], dy[c], 3);
  // Per pixel, the derivatives of the channel whose |dx| + |dy| is largest, eight pixels at a time.
  gx.create(image.size(), CV_16S);
  gy.create(image.size(), CV_16S);
  for (int y = 0; y < image.rows; ++y) {
    const int16_t *x0 = dx[0].ptr<int16_t>(y), *x1 = dx[1].ptr<int16_t>(y), *x2 = dx[2].ptr<int16_t>(y);
    const int16_t *y0 = dy[0].ptr<int16_t>(y), *y1 = dy[1].ptr<int16_t>(y), *y2 = dy[2].ptr<int16_t>(y);
    int16_t* ox = gx.ptr<int16_t>(y);
    int16_t* oy = gy.ptr<int16_t>(y);
    int x = 0;
    for (; x + cv::v_int16x8::nlanes <= image.cols; x += cv::v_int16x8::nlanes) {
      const cv::v_int16x8 a0 = cv::v_load(x0 + x), b0 = cv::v_load(y0 + x), a1 = cv::v_load(x1 + x), b1 = cv::v_load(y1 + x);
      const cv::v_int16x8 a2 = cv::v_load(x2 + x), b2 = cv::v_load(y2 + x);
      const cv::v_int16x8 m0 = cv::v_reinterpret_as_s16(cv::v_add_wrap(cv::v_abs(a0), cv::v_abs(b0)));
      const cv::v_int16x8 m1 = cv::v_reinterpret_as_s16(cv::v_add_wrap(cv::v_abs(a1), cv::v_abs(b1)));
      const cv::v_int16x8 m2 = cv::v_reinterpret_as_s16(cv::v_add_wrap(cv::v_abs(a2), cv::v_abs(b2)));
      const cv::v_int16x8 first = m1 > m0, second = m2 > cv::v_max(m0, m1);
      cv::v_store(ox + x, cv::v_select(second, a2, cv::v_select(first, a1, a0)));
      cv::v_store(oy + x, cv::v_select(second, b2, cv::v_select(first, b1, b0)));
    }
    for (; x < image.cols; ++x) {
      const int m0 = std::abs(x0[x]) + std::abs(y0[x]), m1 = std::abs(x1[x]) + std::abs(y1[x]), m2 = std::abs(x2[x]) + std::abs(y2[x]);
      const bool second = m2 > std::max(m0, m1), first = m1 > m0;
      ox[x] = second ? x2[x] : first ? x1[x] : x0[x];
      oy[x] = second ? y2[x] : first ? y1[x] : y0[x];
    }
  }
  cv::Canny(gx, gy, edges, low, high, true);
  return edges;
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

// The candidates of one object joined into one circle through all their
// contour points (Algorithm 1, step 3), then validated against the edge map
// (eq. 3-17, 3-18); best supported first. Joining comes first: one short arc
// of a rim broken by clutter or a patterned background gives a circle too
// rough to meet the edge map, the arcs of all its pieces together do not.
template <typename RadiusOk>
std::vector<Circle> JoinedCandidates(std::vector<Candidate> candidates, const cv::Mat& edges_near, const CircleOptions& o,
                                     const RadiusOk& radius_ok) {
  // Longest arcs first: they fix an object's circle best.
  std::stable_sort(candidates.begin(), candidates.end(), [](const Candidate& a, const Candidate& b) { return a.points.size() > b.points.size(); });
  std::vector<Candidate> joined;
  std::vector<int> members;
  for (Candidate& c : candidates) {
    const auto same = std::find_if(joined.begin(), joined.end(), [&](const Candidate& j) { return SameObject(j.circle, c.circle); });
    if (same == joined.end()) {
      joined.push_back(std::move(c));
      members.push_back(1);
    } else {
      same->points.insert(same->points.end(), c.points.begin(), c.points.end());
      same->circle.complete = same->circle.complete || c.circle.complete;
      ++members[same - joined.begin()];
    }
  }
  std::vector<Candidate> valid;
  for (size_t i = 0; i < joined.size(); ++i) {
    Candidate& j = joined[i];
    j.alpha = Reinforcement(j.circle, edges_near);
    if (members[i] > 1) {
      if (std::optional<Circle> fit = FitCircle(j.points, nullptr, false)) {
        const double alpha = radius_ok(fit->radius) ? Reinforcement(*fit, edges_near) : 0.0;
        if (alpha >= j.alpha) {
          fit->complete = j.circle.complete;
          j.circle = *fit;
          j.alpha = alpha;
        }
      }
    }
    if (j.alpha >= o.min_candidate_support) valid.push_back(std::move(j));
  }
  std::stable_sort(valid.begin(), valid.end(), [](const Candidate& a, const Candidate& b) { return a.alpha > b.alpha; });
  std::vector<Circle> unique;
  for (const Candidate& v : valid) unique.push_back(v.circle);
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
  // Colour images keep their colour: a round object that differs from its
  // surround in hue more than in brightness has edges in colour only.
  const cv::Mat eight = Eight(image(roi));
  cv::Mat blurred;
  if (o.blur_sigma_px > 0) {
    // Truncated at ±2σ: half the time of OpenCV's default ±3σ kernel, and the same edges.
    const int size = 2 * static_cast<int>(std::ceil(2 * o.blur_sigma_px)) + 1;
    cv::GaussianBlur(eight, blurred, cv::Size(size, size), o.blur_sigma_px);
  } else {
    blurred = eight;
  }
  // Candidates come from a half-size copy when allowed (a quarter of the
  // pixels to edge-trace); the refinement below works at full size.
  const int scale = o.half_size_candidates && roi.width >= 64 && roi.height >= 64 ? 2 : 1;
  cv::Mat source;
  if (scale == 2) {
    cv::pyrDown(eight, source);
  } else {
    source = blurred;
  }
  const cv::Mat edges = EdgeMap(source, o.canny_low, o.canny_high);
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
  thread_local cv::Mat grey_float;
  if (o.refine) blurred.convertTo(grey_float, CV_32F);  // 1 or 3 channels
  for (Circle c : unique) {
    c.centre *= scale;
    c.radius *= scale;
    Circle result = c;
    if (o.refine) {
      // A candidate on a circle already refined would only find it again.
      if (std::any_of(found.begin(), found.end(), [&](const Circle& f) { return SameCircle(f, c); })) continue;
      const std::optional<Circle> refined = RefineOnRadialEdges(grey_float, c, 0.6 * o.min_score);
      if (!refined || !full_radius_ok(refined->radius) || refined->score < RequiredScore(o.min_score, *refined) ||
          refined->longest_arc < o.min_arc_share ||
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
