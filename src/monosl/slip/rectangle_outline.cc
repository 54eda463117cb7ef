#include "monosl/slip/rectangle_outline.h"

#include <opencv2/imgproc.hpp>
#include <algorithm>
#include <iterator>
#include <limits>
#include <optional>
#include <cmath>

#include "monosl/core/dark_regions.h"
#include "monosl/core/statistics.h"

namespace monosl::slip {
namespace {

constexpr int kLevels = 12;             // grey levels tried, evenly between the 2nd and 98th percentile
constexpr double kStepPx = 4.0;         // an edge's step is measured this far either side of it
constexpr int kStepSamples = 9;         // … at this many places along it
constexpr double kSameOutlinePx = 6.0;  // outlines whose vertices all lie this close are one
constexpr double kNotchShare = 0.15;    // in-view stretches of a region's outline besides the longest: at most this share of it
constexpr double kAlignReachPx = 30.0;  // an outline's edge is moved at most this far …
constexpr double kAlignTurnDeg = 3.0;   // … and turned at most this much to where the image steps most
constexpr int kAlignSamples = 40;       // places along an edge its step is averaged over
constexpr int kCoverageParts = 10;      // an edge is judged a step or not in this many parts …
constexpr int kPartSamples = 8;         // … each averaged over this many places
constexpr int kAligned = 3;             // the best outlines of a pass aligned and offered
constexpr double kSpeckPx = 10.0;       // dark specks narrower than this (full-resolution px) are grain
constexpr double kBorderMarginPx = 8.0; // a corner this close to the image border is out of view

// The passes, cheapest first: the region image's scale (full-resolution
// pixels per pixel) and its smoothing (σ in full-resolution pixels). Grain as
// coarse as a faint label's step breaks its region up; smoothing over the
// grain joins it again.
struct Pass {
  int scale;
  double sigma_px;
};
constexpr Pass kPasses[] = {{4, 3.0}, {2, 0.0}, {4, 6.0}};

Eigen::Vector2d ToEigen(const cv::Point& p) { return Eigen::Vector2d(p.x, p.y); }

// A region image pixel's centre in full-resolution pixels.
Eigen::Vector2d FullResolution(const Eigen::Vector2d& p, int scale) {
  return scale * p + Eigen::Vector2d::Constant(0.5 * (scale - 1));
}

bool AtBorder(const cv::Point& p, const cv::Size& size) {
  return p.x <= 1 || p.y <= 1 || p.x >= size.width - 2 || p.y >= size.height - 2;
}

double Length(const std::vector<cv::Point>& stretch) { return stretch.size() >= 2 ? cv::arcLength(stretch, false) : 0.0; }

// The stretch simplified to exactly `vertices` vertices (full resolution), if
// some tolerance gives that many.
std::optional<std::vector<Eigen::Vector2d>> Simplified(const std::vector<cv::Point>& stretch, int vertices, double length, int scale) {
  for (double share : {0.01, 0.02, 0.035}) {
    std::vector<cv::Point> poly;
    cv::approxPolyDP(stretch, poly, std::max(1.0, share * length), false);
    if (static_cast<int>(poly.size()) != vertices) continue;
    std::vector<Eigen::Vector2d> out;
    for (const cv::Point& p : poly) out.push_back(FullResolution(ToEigen(p), scale));
    return out;
  }
  return std::nullopt;
}

// Whether a full-resolution point lies well inside the view: not in the band
// along the border where contour points count as on it.
bool InView(const Eigen::Vector2d& p, const cv::Size& full_size) {
  const double m = kBorderMarginPx;
  return p.x() >= m && p.y() >= m && p.x() < full_size.width - m && p.y() < full_size.height - m;
}

// The polyline of the contour's stretch inside the view, simplified to
// three segments; false when the region is not a partly visible rectangle.
// Grain can cut into the region where it meets the border: stretches into
// the view that are short beside the longest are such notches.
bool PartialOutline(const std::vector<cv::Point>& contour, const cv::Size& size, int scale, Outline* out) {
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
  // The stretches by length; `order` keeps where each lies along the contour.
  std::vector<int> order(stretches.size());
  std::vector<double> length(stretches.size());
  for (size_t k = 0; k < order.size(); ++k) {
    order[k] = static_cast<int>(k);
    length[k] = Length(stretches[k]);
  }
  std::sort(order.begin(), order.end(), [&](int a, int b) { return length[a] > length[b]; });
  if (order.empty() || stretches[order[0]].size() < 4) return false;
  const double longest = length[order[0]];
  double others = 0;
  for (size_t k = 1; k < order.size(); ++k) others += length[order[k]];
  // The three edges in one stretch: the region leaves the view across both sides.
  if (others <= kNotchShare * longest) {
    const std::optional<std::vector<Eigen::Vector2d>> poly = Simplified(stretches[order[0]], 4, longest, scale);
    if (!poly) return false;
    for (int k = 0; k < 4; ++k) out->v[k] = (*poly)[k];
    out->whole = false;
    return true;
  }
  // Two stretches: the end edge too runs out of view, so one corner lies
  // beyond the border, where the end edge and the other side meet.
  const double second = length[order[1]];
  if (stretches[order[1]].size() < 2 || others - second > kNotchShare * longest) return false;
  // The corner lies in the border run from where one stretch leaves the view
  // to where the other comes back: whichever way round puts it nearest.
  double best = 1e300;
  for (const auto& [first_stretch, then] : {std::pair{order[0], order[1]}, std::pair{order[1], order[0]}}) {
    for (const auto& [a_vertices, b_vertices] : {std::pair{3, 2}, std::pair{2, 3}}) {
      const auto pa = Simplified(stretches[first_stretch], a_vertices, longest, scale),
                 pb = Simplified(stretches[then], b_vertices, longest, scale);
      if (!pa || !pb) continue;
      const Eigen::Vector2d a0 = (*pa)[pa->size() - 2], a1 = pa->back(), b0 = (*pb)[0], b1 = (*pb)[1];
      const auto corner = Intersect(LineThrough(a0, a1), LineThrough(b0, b1));
      if (!corner || InView(*corner, size * scale)) continue;
      const double reach = (*corner - a1).norm() + (*corner - b0).norm();
      if (reach >= best) continue;
      best = reach;
      std::vector<Eigen::Vector2d> v(pa->begin(), pa->end() - 1);
      v.push_back(*corner);
      v.insert(v.end(), pb->begin() + 1, pb->end());
      for (int k = 0; k < 4; ++k) out->v[k] = v[k];
      out->whole = false;
    }
  }
  return best < 1e300;
}

// Which side of the laser line an image point lies on (signed px, undistorted).
double LaserSide(const ImageLine& laser, const PinholeCamera& camera, const Eigen::Vector2d& pixel) {
  const auto u = camera.UndistortPixel(pixel);
  return u ? laser.homogeneous.dot(Eigen::Vector3d(u->x(), u->y(), 1)) : 0.0;
}

enum class WholeFit { kOk, kNotARectangle, kNotCrossed };

// A rectangle wholly in view: its sides are the opposite pair the laser
// crosses, l1 the end nearer the laser.
WholeFit WholeOutline(const std::vector<cv::Point>& contour, int scale, const ImageLine& laser, const PinholeCamera& camera, Outline* out) {
  std::vector<cv::Point> quad;
  cv::approxPolyDP(contour, quad, 0.02 * cv::arcLength(contour, true), true);
  if (quad.size() != 4 || !cv::isContourConvex(quad)) return WholeFit::kNotARectangle;
  std::array<Eigen::Vector2d, 4> q;
  std::array<double, 4> s;
  for (int k = 0; k < 4; ++k) {
    q[k] = FullResolution(ToEigen(quad[k]), scale);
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
double MeanStep(const cv::Mat& smooth, const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& inside,
                int samples) {
  const Eigen::Vector2d along = (b - a).normalized();
  Eigen::Vector2d out(-along.y(), along.x());
  if (out.dot(inside - a) > 0) out = -out;
  double sum = 0;
  int n = 0;
  for (int k = 0; k < samples; ++k) {
    const Eigen::Vector2d c = a + (0.1 + 0.8 * k / (samples - 1)) * (b - a);
    const Eigen::Vector2d o = c + kStepPx * out, i = c - kStepPx * out;
    const double light = SampleBilinear(smooth, o.x(), o.y()), dark = SampleBilinear(smooth, i.x(), i.y());
    if (std::isfinite(light) && std::isfinite(dark)) {
      sum += light - dark;
      ++n;
    }
  }
  return n >= samples / 2 ? sum / n : -std::numeric_limits<double>::infinity();
}

// Cuts the segment a → b to the part at least `margin` inside the image;
// false when none of it is.
bool ClipToView(const cv::Size& size, double margin, Eigen::Vector2d* a, Eigen::Vector2d* b) {
  double t0 = 0.0, t1 = 1.0;
  const Eigen::Vector2d d = *b - *a;
  const Eigen::Vector2d low(margin, margin), high(size.width - 1 - margin, size.height - 1 - margin);
  for (int axis = 0; axis < 2; ++axis) {
    if (std::abs(d[axis]) < 1e-12) {
      if ((*a)[axis] < low[axis] || (*a)[axis] > high[axis]) return false;
      continue;
    }
    double ta = (low[axis] - (*a)[axis]) / d[axis], tb = (high[axis] - (*a)[axis]) / d[axis];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
  }
  if (t1 <= t0) return false;
  const Eigen::Vector2d start = *a + t0 * d;
  *b = *a + t1 * d;
  *a = start;
  return true;
}

// Moves the edge a → b to the line nearby across which the image steps the
// most: shifted up to kAlignReachPx and turned up to kAlignTurnDeg about its
// middle, coarse then fine. A region's outline follows grain and noise; the
// step integrated along a line does not.
void AlignEdge(const cv::Mat& smooth, const Eigen::Vector2d& inside, Eigen::Vector2d* a, Eigen::Vector2d* b) {
  // Only the part in view can be aligned (an edge may run out of it).
  if (!ClipToView(smooth.size(), kStepPx + kAlignReachPx + 1.0, a, b)) return;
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
  // Coarse to fine, to half a pixel: the sub-pixel edge points are found
  // about the aligned line afterwards.
  struct Stage {
    double shift_step;  // px
    int shifts;         // each way
    double turn_step_deg;
    int turns;  // each way
    int samples;
  };
  const Stage stages[] = {{kAlignReachPx / 15.0, 15, kAlignTurnDeg / 3.0, 3, kAlignSamples / 2}, {0.5, 4, 0.25, 2, kAlignSamples}};
  for (const Stage& stage : stages) {
    double best = -std::numeric_limits<double>::infinity(), best_turn = 0, best_shift = 0;
    for (int t = -stage.turns; t <= stage.turns; ++t) {
      for (int d = -stage.shifts; d <= stage.shifts; ++d) {
        Eigen::Vector2d p, q;
        line(t * stage.turn_step_deg * M_PI / 180.0, d * stage.shift_step, &p, &q);
        const double step = MeanStep(smooth, p, q, inside, stage.samples);
        if (step > best) {
          best = step;
          best_turn = t * stage.turn_step_deg * M_PI / 180.0;
          best_shift = d * stage.shift_step;
        }
      }
    }
    angle += best_turn;
    offset += best_shift;
  }
  line(0.0, 0.0, a, b);
}

// Aligns the outline's three edges and puts its vertices where they meet.
void AlignEdges(const cv::Mat& smooth, Outline* o) {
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
  std::vector<float> values;
  values.reserve(half.total() / 4 + half.cols);
  for (int y = 0; y < half.rows; y += 2) {
    const float* row = half.ptr<float>(y);
    for (int x = 0; x < half.cols; x += 2) values.push_back(row[x]);
  }
  const double low = Percentile(values, 0.02), high = Percentile(values, 0.98);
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
  // The step is averaged over each part of the edge, so that grain finer
  // than a part does not count as a break.
  int strong = 0, parts = 0;
  for (int part = 0; part < kCoverageParts; ++part) {
    double sum = 0;
    int n = 0;
    for (int k = 0; k < kPartSamples; ++k) {
      const double t = 0.1 + 0.8 * (part + (k + 0.5) / kPartSamples) / kCoverageParts;
      const Eigen::Vector2d c = a + t * (b - a), o = c + kStepPx * out, i = c - kStepPx * out;
      const double light = SampleBilinear(smooth, o.x(), o.y()), dark = SampleBilinear(smooth, i.x(), i.y());
      if (!std::isfinite(light) || !std::isfinite(dark)) continue;
      sum += light - dark;
      ++n;
    }
    if (n < kPartSamples / 2) continue;
    ++parts;
    strong += sum / n >= level;
  }
  return parts ? static_cast<double>(strong) / parts : 0.0;
}

namespace {

// Candidate outlines of the dark regions of `region` (an image `scale` times
// smaller than `smooth`) at a ladder of grey levels.
void CollectOutlines(const cv::Mat& smooth, const cv::Mat& region, int scale, const ImageLine& laser, const PinholeCamera& camera,
                     const OutlineSearch& search, std::vector<Outline>* found, bool* uncrossed) {
  const int band = 2 * search.laser_band_px / scale + 1;  // the laser's band, both sides
  const cv::Mat close = cv::getStructuringElement(cv::MORPH_RECT, search.across ? cv::Size(1, band) : cv::Size(band, 1));
  const cv::Mat pinholes = cv::getStructuringElement(cv::MORPH_RECT, cv::Size(3, 3));
  const int speck = std::max(3, static_cast<int>(std::lround(kSpeckPx / scale)) | 1);
  const cv::Mat specks = cv::getStructuringElement(cv::MORPH_RECT, cv::Size(speck, speck));
  const double min_area = search.min_area_fraction * region.total();
  for (double level : Levels(region)) {
    cv::Mat dark;
    cv::threshold(region, dark, level, 255, cv::THRESH_BINARY_INV);
    dark.convertTo(dark, CV_8U);
    // Grain's pinholes and the laser's light across a dark region closed over,
    // and the dark specks of grain that bridge it to its surroundings cut off.
    cv::morphologyEx(dark, dark, cv::MORPH_CLOSE, pinholes);
    cv::morphologyEx(dark, dark, cv::MORPH_OPEN, specks);
    cv::morphologyEx(dark, dark, cv::MORPH_CLOSE, close);
    for (const std::vector<cv::Point>& contour : RegionContours(dark, min_area, true)) {
      if (cv::contourArea(contour) > 0.9 * region.total()) continue;
      Outline o;
      const bool touches = std::any_of(contour.begin(), contour.end(), [&](const cv::Point& p) { return AtBorder(p, region.size()); });
      if (touches) {
        if (!PartialOutline(contour, region.size(), scale, &o)) continue;
        const bool crossed = LaserSide(laser, camera, o.v[0]) * LaserSide(laser, camera, o.v[1]) < 0 &&
                             LaserSide(laser, camera, o.v[2]) * LaserSide(laser, camera, o.v[3]) < 0;
        if (!crossed) {
          *uncrossed = true;
          continue;
        }
      } else {
        const WholeFit fit = WholeOutline(contour, scale, laser, camera, &o);
        *uncrossed = *uncrossed || fit == WholeFit::kNotCrossed;
        if (fit != WholeFit::kOk) continue;
      }
      MeasureSteps(smooth, &o);
      if (o.score > 0) found->push_back(o);
    }
  }
}

}  // namespace

int OutlinePasses() { return static_cast<int>(std::size(kPasses)); }

std::vector<Outline> FindRectangleOutlines(const cv::Mat& smooth, const ImageLine& laser, const PinholeCamera& camera,
                                           const OutlineSearch& search, int pass, bool* uncrossed) {
  // The outline is only a start for the sub-pixel edges: a reduced image is enough.
  const Pass& p = kPasses[std::clamp(pass, 0, OutlinePasses() - 1)];
  cv::Mat region;
  cv::resize(smooth, region, cv::Size(smooth.cols / p.scale, smooth.rows / p.scale), 0, 0, cv::INTER_AREA);
  if (p.sigma_px > 0) cv::GaussianBlur(region, region, cv::Size(0, 0), p.sigma_px / p.scale);
  std::vector<Outline> found;
  CollectOutlines(smooth, region, p.scale, laser, camera, search, &found, uncrossed);
  std::sort(found.begin(), found.end(), [](const Outline& a, const Outline& b) { return a.score > b.score; });
  std::vector<Outline> distinct;
  for (const Outline& o : found) {
    if (distinct.size() == kAligned) break;
    if (std::none_of(distinct.begin(), distinct.end(), [&](const Outline& d) { return SameOutline(o, d); })) distinct.push_back(o);
  }
  return distinct;
}

void AlignOutline(const cv::Mat& smooth, Outline* o) {
  AlignEdges(smooth, o);
  MeasureSteps(smooth, o);
}

}  // namespace monosl::slip
