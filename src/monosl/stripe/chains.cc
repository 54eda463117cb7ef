#include "monosl/stripe/chains.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "monosl/core/statistics.h"

namespace monosl::stripe {
namespace {

constexpr int kCourseFitPx = 40;       // a piece's course at an end: a line through this much of it
constexpr double kMaxOverlapPx = 40;   // pieces may overlap this much along and still continue each other
constexpr double kSlopeSlack = 0.08;   // their courses' slopes may differ by this …
constexpr double kLightShare = 0.15;   // … and the light along the break must reach this share of the stripes'
constexpr double kLightNoise = 3.0;    // … and this many noise σ …
constexpr double kLitShare = 0.6;      // … on this share of the break's columns
constexpr double kMinAspect = 12.0;    // a stripe is this many times longer than its profile is wide …
constexpr double kMaxScatterPx = 0.8;  // … and its centres wander less than this about their course
constexpr int kScatterStep = 4;        // the scatter from second differences of centres this far apart

// RMS of second differences of a piece's centres kScatterStep apart, over √6: the centres' scatter about a local line.
void AddScatter(const StripePiece& p, double* sum2, int* count) {
  for (size_t i = kScatterStep; i + kScatterStep < p.points.size(); ++i) {
    const double d2 = p.points[i - kScatterStep].pixel.y() - 2.0 * p.points[i].pixel.y() + p.points[i + kScatterStep].pixel.y();
    *sum2 += d2 * d2 / 6.0;
    ++*count;
  }
}

struct Course {
  double a = 0, b = 0;  // y = a + b·x
  double At(double x) const { return a + b * x; }
};

// The line through a piece's points within kCourseFitPx of one end.
Course CourseAt(const StripePiece& piece, bool at_start) {
  const double x_end = at_start ? piece.points.front().pixel.x() : piece.points.back().pixel.x();
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  int n = 0;
  for (const StripePoint& p : piece.points) {
    if (std::abs(p.pixel.x() - x_end) > kCourseFitPx) continue;
    sx += p.pixel.x();
    sy += p.pixel.y();
    sxx += p.pixel.x() * p.pixel.x();
    sxy += p.pixel.x() * p.pixel.y();
    ++n;
  }
  Course c;
  const double d = n * sxx - sx * sx;
  c.b = n >= 3 && d > 1e-9 ? (n * sxy - sx * sy) / d : 0.0;
  c.a = n > 0 ? (sy - c.b * sx) / n : piece.points.front().pixel.y();
  return c;
}

struct PieceEnds {
  double x0 = 0, x1 = 0;  // extent along the stripe
  Course head, tail;
};

template <typename T>
double Pixel(const cv::Mat& m, int x, int y) {
  return m.ptr<T>(std::clamp(y, 0, m.rows - 1))[std::clamp(x, 0, m.cols - 1)];
}

// The share of the break's columns, on the course from (x_a, y_a) to
// (x_b, y_b), where the stripe's light goes on: the brightest pixel near the
// course lies on it and stands at least `level` above the background a
// little further out. A side wall or a floor seen in a gap lights pixels off
// the course; a speckle dropout dims the stripe but leaves it in place.
template <typename T>
double LitShareOfBreak(const ChainContext& c, double x_a, double y_a, double x_b, double y_b, double level) {
  const int reach = static_cast<int>(std::ceil(1.5 * c.sigma_px)) + 1;
  const int beside = reach + 2 + static_cast<int>(std::ceil(c.sigma_px));
  const double on_course = std::max(1.5, c.sigma_px);
  int columns = 0, lit = 0;
  for (int x = static_cast<int>(std::ceil(x_a)); x <= static_cast<int>(std::floor(x_b)); ++x) {
    if (x < 0 || x >= c.signal.cols) continue;
    const double t = x_b > x_a ? (x - x_a) / (x_b - x_a) : 0.5;
    const double course = y_a + t * (y_b - y_a);
    const int y = static_cast<int>(std::lround(course));
    double peak = -1e300;
    int at = y;
    for (int k = -reach; k <= reach; ++k) {
      const double v = Pixel<T>(c.signal, x, y + k);
      if (v > peak) {
        peak = v;
        at = y + k;
      }
    }
    const double background = 0.5 * (Pixel<T>(c.signal, x, y - beside) + Pixel<T>(c.signal, x, y + beside));
    ++columns;
    lit += peak - background >= level && std::abs(at - course) <= on_course;
  }
  return columns ? static_cast<double>(lit) / columns : 1.0;
}

struct Join {
  double cost;
  int from, to;
};

// The cost of B continuing A, or a negative value when it does not.
double JoinCost(const ChainContext& c, const StripeOptions& o, const StripePiece& a, const PieceEnds& ea,
                const StripePiece& b, const PieceEnds& eb) {
  const double gap = eb.x0 - ea.x1;
  if (gap > o.max_break_px || gap < -kMaxOverlapPx) return -1.0;
  if (eb.x1 <= ea.x1 || eb.x0 <= ea.x0) return -1.0;  // B must reach on beyond A
  // A short piece's course is uncertain in slope: the slack grows as it shortens.
  if (std::abs(ea.tail.b - eb.head.b) > kSlopeSlack + 4.0 / std::max(10.0, std::min(ea.x1 - ea.x0, eb.x1 - eb.x0))) return -1.0;
  const double tolerance = std::max(1.5, 1.5 * c.sigma_px) + 0.02 * std::max(0.0, gap);
  double offset;
  if (gap >= 0) {
    const double middle = 0.5 * (ea.x1 + eb.x0);
    offset = std::abs(ea.tail.At(middle) - eb.head.At(middle));
  } else {
    // Overlapping: compare where both hold points.
    std::vector<double> d;
    for (const StripePoint& p : b.points) {
      if (p.pixel.x() > ea.x1) break;
      d.push_back(std::abs(p.pixel.y() - ea.tail.At(p.pixel.x())));
    }
    offset = d.empty() ? 1e9 : Median(std::move(d));
  }
  if (offset > tolerance) return -1.0;
  if (gap > 2.0) {
    const double x_a = ea.x1, x_b = eb.x0;
    const double level = std::max(kLightShare * std::min(a.mean_intensity, b.mean_intensity), kLightNoise * c.noise);
    const double lit = c.signal.depth() == CV_8U ? LitShareOfBreak<uint8_t>(c, x_a, ea.tail.At(x_a), x_b, eb.head.At(x_b), level)
                                                 : LitShareOfBreak<uint16_t>(c, x_a, ea.tail.At(x_a), x_b, eb.head.At(x_b), level);
    if (lit < kLitShare) return -1.0;
  }
  return offset / tolerance + std::max(0.0, gap) / std::max(1.0, static_cast<double>(o.max_break_px));
}

}  // namespace

std::vector<StripeChain> JoinPiecesIntoChains(const ChainContext& context, const StripeOptions& options,
                                              std::vector<StripePiece>* pieces) {
  const int n = static_cast<int>(pieces->size());
  std::vector<PieceEnds> ends(n);
  for (int i = 0; i < n; ++i) {
    const StripePiece& p = (*pieces)[i];
    ends[i].x0 = std::min(p.ends[0].x(), p.ends[1].x());
    ends[i].x1 = std::max(p.ends[0].x(), p.ends[1].x());
    ends[i].head = CourseAt(p, true);
    ends[i].tail = CourseAt(p, false);
  }
  std::vector<Join> joins;
  for (int a = 0; a < n; ++a) {
    for (int b = 0; b < n; ++b) {
      if (a == b || ends[b].x0 < ends[a].x1 - kMaxOverlapPx || ends[b].x0 > ends[a].x1 + options.max_break_px) continue;
      const double cost = JoinCost(context, options, (*pieces)[a], ends[a], (*pieces)[b], ends[b]);
      if (cost >= 0.0) joins.push_back({cost, a, b});
    }
  }
  std::sort(joins.begin(), joins.end(), [](const Join& x, const Join& y) { return x.cost < y.cost; });
  std::vector<int> next(n, -1), previous(n, -1);
  auto head_of = [&](int i) {
    while (previous[i] >= 0) i = previous[i];
    return i;
  };
  for (const Join& j : joins) {
    if (next[j.from] >= 0 || previous[j.to] >= 0 || head_of(j.from) == head_of(j.to)) continue;
    next[j.from] = j.to;
    previous[j.to] = j.from;
  }
  std::vector<StripeChain> chains;
  for (int i = 0; i < n; ++i) {
    if (previous[i] >= 0) continue;
    StripeChain chain;
    double x0 = 1e300, x1 = -1e300, light = 0, width = 0, scatter2 = 0;
    int points = 0, scatter_count = 0;
    for (int k = i; k >= 0; k = next[k]) {
      StripePiece& p = (*pieces)[k];
      p.chain = static_cast<int>(chains.size());
      chain.pieces.push_back(k);
      x0 = std::min(x0, ends[k].x0);
      x1 = std::max(x1, ends[k].x1);
      light += p.mean_intensity * p.points.size();
      width += p.mean_width * p.points.size();
      points += static_cast<int>(p.points.size());
      AddScatter(p, &scatter2, &scatter_count);
    }
    chain.length_px = x1 - x0;
    chain.mean_intensity = points ? light / points : 0.0;
    chain.width_px = points ? width / points : 0.0;
    chain.scatter_px = scatter_count ? std::sqrt(scatter2 / scatter_count) : 0.0;
    chains.push_back(std::move(chain));
  }
  return chains;
}

bool LooksLikeStripe(const StripeChain& chain, double min_length_px) {
  return chain.length_px >= min_length_px && chain.length_px >= kMinAspect * chain.width_px && chain.scatter_px <= kMaxScatterPx;
}

}  // namespace monosl::stripe
