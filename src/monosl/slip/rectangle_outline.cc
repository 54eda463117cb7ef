#include "monosl/slip/rectangle_outline.h"

#include <opencv2/imgproc.hpp>
#include <algorithm>
#include <cmath>

#include "monosl/core/dark_regions.h"
#include "monosl/core/statistics.h"

namespace monosl::slip {
namespace {

constexpr int kLevels = 12;           // grey levels tried, evenly between the 2nd and 98th percentile
constexpr double kStepPx = 4.0;       // an edge's step is measured this far either side of it
constexpr int kStepSamples = 9;       // … at this many places along it
constexpr double kSameOutlinePx = 6.0;  // outlines whose vertices all lie this close are one
constexpr double kNotchShare = 0.15;
constexpr double kAlignReachPx = 10.0;  // an outline's edge is moved at most this far …
constexpr double kAlignTurnDeg = 3.0;   // … and turned at most this much to where the image steps most
constexpr int kAlignSamples = 40;       // places along an edge its step is averaged over
constexpr int kAligned = 4;             // the best outlines aligned and offered    // in-view stretches of a region's outline besides the longest: at most this share of it

Eigen::Vector2d ToEigen(const cv::Point& p) { return Eigen::Vector2d(p.x, p.y); }

// A half-resolution pixel's centre in full-resolution pixels.
Eigen::Vector2d FullResolution(const Eigen::Vector2d& p) { return 2.0 * p + Eigen::Vector2d(0.5, 0.5); }

bool AtBorder(const cv::Point& p, const cv::Size& size) {
  return p.x <= 1 || p.y <= 1 || p.x >= size.width - 2 || p.y >= size.height - 2;
}

// The polyline of the contour's stretch inside the view, simplified to
// three segments; false when the region is not a partly visible rectangle.
// Grain can cut into the region where it meets the border: stretches into
// the view that are short beside the longest are such notches.
bool PartialOutline(const std::vector<cv::Point>& contour, const cv::Size& size, Outline* out) {
  const int n = static_cast<int>(contour.size());
  std::vector<std::vector<cv::Point>> stretches;  // runs of points inside the view
  int first = -1;
  for (int i = 0; i < n; ++i) {
    if (AtBorder(contour[i], size) && !AtBorder(contour[(i + 1) % n], size)) {
      first = (i + 1) % n;
      break;
    }
  }
  if (first < 0) return false;
  for (int k = 0; k < n; ++k) {
    const cv::Point& p = contour[(first + k) % n];
    if (AtBorder(p, size)) continue;
    if (k == 0 || AtBorder(contour[(first + k - 1) % n], size)) stretches.emplace_back();
    stretches.back().push_back(p);
  }
  double longest = 0, others = 0;
  const std::vector<cv::Point>* chain = nullptr;
  for (const auto& s : stretches) {
    const double length = s.size() >= 2 ? cv::arcLength(s, false) : 0.0;
    if (length > longest) {
      others += longest;
      longest = length;
      chain = &s;
    } else {
      others += length;
    }
  }
  if (!chain || chain->size() < 4 || others > kNotchShare * longest) return false;
  for (double share : {0.01, 0.02, 0.035}) {
    std::vector<cv::Point> poly;
    cv::approxPolyDP(*chain, poly, std::max(1.0, share * longest), false);
    if (poly.size() != 4) continue;
    for (int k = 0; k < 4; ++k) out->v[k] = FullResolution(ToEigen(poly[k]));
    out->whole = false;
    return true;
  }
  return false;
}

// Which side of the laser line an image point lies on (signed px, undistorted).
double LaserSide(const ImageLine& laser, const PinholeCamera& camera, const Eigen::Vector2d& pixel) {
  const auto u = camera.UndistortPixel(pixel);
  return u ? laser.homogeneous.dot(Eigen::Vector3d(u->x(), u->y(), 1)) : 0.0;
}

enum class WholeFit { kOk, kNotARectangle, kNotCrossed };

// A rectangle wholly in view: its sides are the opposite pair the laser
// crosses, l1 the end nearer the laser.
WholeFit WholeOutline(const std::vector<cv::Point>& contour, const ImageLine& laser, const PinholeCamera& camera, Outline* out) {
  std::vector<cv::Point> quad;
  cv::approxPolyDP(contour, quad, 0.02 * cv::arcLength(contour, true), true);
  if (quad.size() != 4 || !cv::isContourConvex(quad)) return WholeFit::kNotARectangle;
  std::array<Eigen::Vector2d, 4> q;
  std::array<double, 4> s;
  for (int k = 0; k < 4; ++k) {
    q[k] = FullResolution(ToEigen(quad[k]));
    s[k] = LaserSide(laser, camera, q[k]);
  }
  // The laser crosses edge k when its two vertices lie on opposite sides of it.
  auto crosses = [&](int k) { return s[k] * s[(k + 1) % 4] < 0; };
  int first_side = -1;
  if (crosses(0) && crosses(2)) first_side = 0;
  if (crosses(1) && crosses(3)) first_side = 1;
  if (first_side < 0) return WholeFit::kNotCrossed;
  // Ends: edges first_side+1 and first_side+3; l1 is the one nearer the laser.
  const int end_a = (first_side + 1) % 4, end_b = (first_side + 3) % 4;
  auto end_distance = [&](int k) { return std::abs(s[k]) + std::abs(s[(k + 1) % 4]); };
  const int end = end_distance(end_a) <= end_distance(end_b) ? end_a : end_b;
  for (int k = 0; k < 4; ++k) out->v[(k + 1) % 4] = q[(end + k) % 4];
  out->whole = true;
  return WholeFit::kOk;
}

// The grey-level step across the edge a → b, light side minus dark side.
double EdgeStep(const cv::Mat& smooth, const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& inside) {
  const Eigen::Vector2d along = (b - a).normalized();
  Eigen::Vector2d out(-along.y(), along.x());
  if (out.dot(inside - a) > 0) out = -out;
  std::vector<double> steps;
  for (int k = 0; k < kStepSamples; ++k) {
    const Eigen::Vector2d c = a + (0.15 + 0.7 * k / (kStepSamples - 1)) * (b - a);
    const Eigen::Vector2d o = c + kStepPx * out, i = c - kStepPx * out;
    const double light = SampleBilinear(smooth, o.x(), o.y()), dark = SampleBilinear(smooth, i.x(), i.y());
    if (std::isfinite(light) && std::isfinite(dark)) steps.push_back(light - dark);
  }
  return steps.size() >= 3 ? Median(std::move(steps)) : 0.0;
}

// The mean step across the line through `a` and `b`, sampled along its middle.
double MeanStep(const cv::Mat& smooth, const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& inside) {
  const Eigen::Vector2d along = (b - a).normalized();
  Eigen::Vector2d out(-along.y(), along.x());
  if (out.dot(inside - a) > 0) out = -out;
  double sum = 0;
  int n = 0;
  for (int k = 0; k < kAlignSamples; ++k) {
    const Eigen::Vector2d c = a + (0.1 + 0.8 * k / (kAlignSamples - 1)) * (b - a);
    const Eigen::Vector2d o = c + kStepPx * out, i = c - kStepPx * out;
    const double light = SampleBilinear(smooth, o.x(), o.y()), dark = SampleBilinear(smooth, i.x(), i.y());
    if (std::isfinite(light) && std::isfinite(dark)) {
      sum += light - dark;
      ++n;
    }
  }
  return n >= kAlignSamples / 2 ? sum / n : 0.0;
}

// Moves the edge a → b to the line nearby across which the image steps the
// most: shifted up to kAlignReachPx and turned up to kAlignTurnDeg about its
// middle, coarse then fine. A region's outline follows grain and noise; the
// step integrated along a line does not.
void AlignEdge(const cv::Mat& smooth, const Eigen::Vector2d& inside, Eigen::Vector2d* a, Eigen::Vector2d* b) {
  const Eigen::Vector2d middle = 0.5 * (*a + *b);
  const double half = 0.5 * (*b - *a).norm();
  if (half < 4.0) return;
  double angle = std::atan2(b->y() - a->y(), b->x() - a->x()), offset = 0.0;
  auto line = [&](double turn, double shift, Eigen::Vector2d* p, Eigen::Vector2d* q) {
    const Eigen::Vector2d along(std::cos(angle + turn), std::sin(angle + turn));
    const Eigen::Vector2d normal(-std::sin(angle), std::cos(angle));
    const Eigen::Vector2d centre = middle + (offset + shift) * normal;
    *p = centre - half * along;
    *q = centre + half * along;
  };
  double turn_step = kAlignTurnDeg * M_PI / 180.0 / 6.0, shift_step = 1.0;
  for (int stage = 0; stage < 2; ++stage) {
    double best = -1e300, best_turn = 0, best_shift = 0;
    const int turns = 6, shifts = stage == 0 ? static_cast<int>(kAlignReachPx) : 4;
    for (int t = -turns; t <= turns; ++t) {
      for (int d = -shifts; d <= shifts; ++d) {
        Eigen::Vector2d p, q;
        line(t * turn_step, d * shift_step, &p, &q);
        const double step = MeanStep(smooth, p, q, inside);
        if (step > best) {
          best = step;
          best_turn = t * turn_step;
          best_shift = d * shift_step;
        }
      }
    }
    angle += best_turn;
    offset += best_shift;
    turn_step /= 6.0;
    shift_step /= 4.0;
  }
  line(0.0, 0.0, a, b);
}

// Aligns the outline's three edges and puts its vertices where they meet.
void AlignOutline(const cv::Mat& smooth, Outline* o) {
  const Eigen::Vector2d inside = 0.25 * (o->v[0] + o->v[1] + o->v[2] + o->v[3]);
  std::array<std::pair<Eigen::Vector2d, Eigen::Vector2d>, 3> edges = {{{o->v[1], o->v[2]}, {o->v[1], o->v[0]}, {o->v[2], o->v[3]}}};
  for (auto& [a, b] : edges) AlignEdge(smooth, inside, &a, &b);
  const auto c1 = Intersect(LineThrough(edges[0].first, edges[0].second), LineThrough(edges[1].first, edges[1].second));
  const auto c2 = Intersect(LineThrough(edges[0].first, edges[0].second), LineThrough(edges[2].first, edges[2].second));
  if (!c1 || !c2) return;
  // The far ends: the old ones moved onto the aligned sides.
  auto onto = [](const std::pair<Eigen::Vector2d, Eigen::Vector2d>& e, const Eigen::Vector2d& p) {
    const Eigen::Vector2d d = (e.second - e.first).normalized();
    return Eigen::Vector2d(e.first + (p - e.first).dot(d) * d);
  };
  o->v[0] = onto(edges[1], o->v[0]);
  o->v[3] = onto(edges[2], o->v[3]);
  o->v[1] = *c1;
  o->v[2] = *c2;
}

void MeasureSteps(const cv::Mat& smooth, Outline* o) {
  const Eigen::Vector2d inside = 0.25 * (o->v[0] + o->v[1] + o->v[2] + o->v[3]);
  o->contrast = {EdgeStep(smooth, o->v[1], o->v[2], inside), EdgeStep(smooth, o->v[1], o->v[0], inside),
                 EdgeStep(smooth, o->v[2], o->v[3], inside)};
  o->score = std::min({o->contrast[0], o->contrast[1], o->contrast[2]});
}

// Grey levels to threshold at: evenly between the 2nd and 98th percentile.
std::vector<double> Levels(const cv::Mat& half) {
  std::vector<double> values;
  for (int y = 0; y < half.rows; y += 2) {
    const float* row = half.ptr<float>(y);
    for (int x = 0; x < half.cols; x += 2) values.push_back(row[x]);
  }
  std::sort(values.begin(), values.end());
  const double low = values[values.size() * 2 / 100], high = values[values.size() * 98 / 100];
  std::vector<double> levels;
  for (int k = 1; k <= kLevels; ++k) levels.push_back(low + (high - low) * k / (kLevels + 1));
  return levels;
}

bool SameOutline(const Outline& a, const Outline& b) {
  for (int k = 0; k < 4; ++k) {
    if ((a.v[k] - b.v[k]).norm() > kSameOutlinePx) return false;
  }
  return true;
}

}  // namespace

double StepCoverage(const cv::Mat& smooth, const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& inside,
                    double level) {
  const Eigen::Vector2d along = (b - a).normalized();
  Eigen::Vector2d out(-along.y(), along.x());
  if (out.dot(inside - a) > 0) out = -out;
  int strong = 0, n = 0;
  for (int k = 0; k < kAlignSamples; ++k) {
    const Eigen::Vector2d c = a + (0.1 + 0.8 * k / (kAlignSamples - 1)) * (b - a);
    const Eigen::Vector2d o = c + kStepPx * out, i = c - kStepPx * out;
    const double light = SampleBilinear(smooth, o.x(), o.y()), dark = SampleBilinear(smooth, i.x(), i.y());
    if (!std::isfinite(light) || !std::isfinite(dark)) continue;
    ++n;
    strong += light - dark >= level;
  }
  return n ? static_cast<double>(strong) / n : 0.0;
}

std::vector<Outline> FindRectangleOutlines(const cv::Mat& smooth, const ImageLine& laser, const PinholeCamera& camera,
                                           const OutlineSearch& search, bool* uncrossed) {
  // The outline is only a start for the sub-pixel edges: half resolution is enough.
  cv::Mat half;
  cv::resize(smooth, half, cv::Size(smooth.cols / 2, smooth.rows / 2), 0, 0, cv::INTER_AREA);
  const int band = search.laser_band_px + 1;  // the laser's band at half resolution, both sides
  const cv::Mat close = cv::getStructuringElement(cv::MORPH_RECT, search.across ? cv::Size(1, band) : cv::Size(band, 1));
  const cv::Mat pinholes = cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(3, 3));
  const double min_area = search.min_area_fraction * half.total();
  std::vector<Outline> found;
  *uncrossed = false;
  for (double level : Levels(half)) {
    cv::Mat dark;
    cv::threshold(half, dark, level, 255, cv::THRESH_BINARY_INV);
    dark.convertTo(dark, CV_8U);
    // Grain's pinholes and the laser's light across a dark region closed over.
    cv::morphologyEx(dark, dark, cv::MORPH_CLOSE, pinholes);
    cv::morphologyEx(dark, dark, cv::MORPH_CLOSE, close);
    for (const std::vector<cv::Point>& contour : RegionContours(dark, min_area, true)) {
      if (cv::contourArea(contour) > 0.9 * half.total()) continue;
      Outline o;
      const bool touches = std::any_of(contour.begin(), contour.end(), [&](const cv::Point& p) { return AtBorder(p, half.size()); });
      if (touches) {
        if (!PartialOutline(contour, half.size(), &o)) continue;
        const bool crossed = LaserSide(laser, camera, o.v[0]) * LaserSide(laser, camera, o.v[1]) < 0 &&
                             LaserSide(laser, camera, o.v[2]) * LaserSide(laser, camera, o.v[3]) < 0;
        if (!crossed) {
          *uncrossed = true;
          continue;
        }
      } else {
        const WholeFit fit = WholeOutline(contour, laser, camera, &o);
        *uncrossed = *uncrossed || fit == WholeFit::kNotCrossed;
        if (fit != WholeFit::kOk) continue;
      }
      o.area = 4.0 * cv::contourArea(contour);
      MeasureSteps(smooth, &o);
      if (o.score > 0) found.push_back(o);
    }
  }
  std::sort(found.begin(), found.end(), [](const Outline& a, const Outline& b) { return a.score > b.score; });
  std::vector<Outline> distinct;
  for (const Outline& o : found) {
    if (distinct.size() == kAligned) break;
    if (std::none_of(distinct.begin(), distinct.end(), [&](const Outline& d) { return SameOutline(o, d); })) distinct.push_back(o);
  }
  for (Outline& o : distinct) {
    AlignOutline(smooth, &o);
    MeasureSteps(smooth, &o);
  }
  std::sort(distinct.begin(), distinct.end(), [](const Outline& a, const Outline& b) { return a.score > b.score; });
  return distinct;
}

}  // namespace monosl::slip
