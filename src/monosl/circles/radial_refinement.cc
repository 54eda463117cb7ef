#include "monosl/circles/radial_refinement.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include "monosl/circles/circle_geometry.h"
#include "monosl/core/bilinear.h"
#include "monosl/core/statistics.h"
#include "monosl/core/units.h"

namespace monosl::circles {
namespace {

constexpr double kStepPx = 0.5;           // sampling step along a ray
constexpr double kRaySpacingPx = 2.0;     // rays this far apart along the rim
constexpr double kMinEdgeGradient = 3.0;  // grey levels per pixel for an edge to count
constexpr double kOnRimPx = 0.6;          // an edge this close to the circle supports it (sub-pixel edges scatter ~0.1 px) …
constexpr double kOnRimShare = 0.05;      // … or this share of the radius (real round objects are not perfect circles)
constexpr int kMaxGapRays = 2;            // an unbroken arc may skip this many rays …
constexpr int kGapShare = 40;             // … or a 40th of the rim
constexpr double kFlatteningNoise = 3.0;  // standard errors a rim's flattening must exceed to count …
constexpr double kMinFlatteningPx = 0.35; // … and pixels (a small rim's pixel grid, blur and JPEG blocks flatten it that much)
// A rim point's gradient must point along its ray within this angle: the
// sides of a small square or an ellipse meet some rays at the right
// distance, but not square-on.
const double kMaxSkew = std::tan(15.0 * kRadPerDeg);
constexpr double kSwitchShare = 0.08;     // changes of polarity around a rim allowed, as a share of its polar rays
constexpr float kPolarShare = 0.25f;      // an edge whose brightness changes less than this share of its colour change has no polarity

struct RayEdge {
  bool found = false;
  Eigen::Vector2d point{0, 0};
  int polarity = 0;  // +1: brighter outside, −1: darker outside, 0: a change of colour more than of brightness
  bool radial = false;  // the gradient there points along the ray
};

// Unit ray directions for n rays, computed once per n.
const std::vector<Eigen::Vector2d>& Directions(int n) {
  thread_local std::vector<std::vector<Eigen::Vector2d>> cache(721);
  std::vector<Eigen::Vector2d>& d = cache[n];
  if (d.empty()) {
    for (int k = 0; k < n; ++k) d.emplace_back(std::cos(2 * M_PI * k / n), std::sin(2 * M_PI * k / n));
  }
  return d;
}

// Brightness of a difference of BGR values (ITU-R 601 weights).
inline float Brightness(const float* d, int channels) { return channels == 3 ? 0.114f * d[0] + 0.587f * d[1] + 0.299f * d[2] : d[0]; }

// Along each ray across the rim, the strongest edge in the band: in colour
// images the length of the change of the BGR vector, so that a rim that
// differs from its surround in hue more than in brightness still has an edge.
template <int C>
std::vector<RayEdge> CastRaysIn(const cv::Mat& image, const Circle& c, double half) {
  const int n = RimRayCount(c.radius);
  const std::vector<Eigen::Vector2d>& directions = Directions(n);
  const int samples = static_cast<int>(2 * half / kStepPx) + 1;
  std::vector<RayEdge> rays(n);
  thread_local std::vector<float> value;
  value.resize(static_cast<size_t>(samples) * C);
  // A grey edge of kMinEdgeGradient per pixel changes every channel by as much: √C times the vector's length.
  const float min_change = static_cast<float>(kMinEdgeGradient * 2 * kStepPx * std::sqrt(static_cast<double>(C)));
  const double max_x = image.cols - 1.001, max_y = image.rows - 1.001;
  float difference[C], across[C], left[C], right[C];
  for (int k = 0; k < n; ++k) {
    const double ux = directions[k].x(), uy = directions[k].y();
    const double r0 = c.radius - half, r1 = c.radius + half;
    const double xa = c.centre.x() + r0 * ux, ya = c.centre.y() + r0 * uy;
    const double xb = c.centre.x() + r1 * ux, yb = c.centre.y() + r1 * uy;
    if (std::min(xa, xb) < 0 || std::min(ya, yb) < 0 || std::max(xa, xb) > max_x || std::max(ya, yb) > max_y) continue;
    for (int i = 0; i < samples; ++i) SampleChannels<float, C>(image, xa + i * kStepPx * ux, ya + i * kStepPx * uy, &value[static_cast<size_t>(i) * C]);
    auto change = [&](int i, int j) {  // |value[j] − value[i]|
      float sum = 0;
      for (int ch = 0; ch < C; ++ch) {
        const float d = value[static_cast<size_t>(j) * C + ch] - value[static_cast<size_t>(i) * C + ch];
        sum += d * d;
      }
      return std::sqrt(sum);
    };
    int best = -1;
    float best_gradient = min_change;
    for (int i = 1; i + 1 < samples; ++i) {
      const float g = change(i - 1, i + 1);
      if (g > best_gradient) {
        best_gradient = g;
        best = i;
      }
    }
    if (best < 2 || best > samples - 3) continue;  // the strongest edge must lie inside the band
    const float a = change(best - 2, best), b = best_gradient, d = change(best, best + 2);
    const float curvature = a - 2 * b + d;
    const double offset = curvature < 0 ? 0.5 * (a - d) / curvature : 0.0;
    rays[k].found = true;
    rays[k].point = c.centre + (r0 + (best + offset) * kStepPx) * Eigen::Vector2d(ux, uy);
    for (int ch = 0; ch < C; ++ch) difference[ch] = value[static_cast<size_t>(best + 1) * C + ch] - value[static_cast<size_t>(best - 1) * C + ch];
    const float brightness = Brightness(difference, C);
    // A colour edge counts for either polarity unless its brightness changes by a quarter of its length.
    rays[k].polarity = brightness > kPolarShare * best_gradient ? 1 : brightness < -kPolarShare * best_gradient ? -1 : 0;
    // The gradient across the ray, one pixel either side of the edge point.
    const Eigen::Vector2d& p = rays[k].point;
    const double tx = p.x() - uy, ty = p.y() + ux, sx = p.x() + uy, sy = p.y() - ux;
    if (std::min(tx, sx) >= 0 && std::min(ty, sy) >= 0 && std::max(tx, sx) <= max_x && std::max(ty, sy) <= max_y) {
      SampleChannels<float, C>(image, tx, ty, left);
      SampleChannels<float, C>(image, sx, sy, right);
      float sum = 0;
      for (int ch = 0; ch < C; ++ch) {
        across[ch] = left[ch] - right[ch];
        sum += across[ch] * across[ch];
      }
      const double across_gradient = 0.5 * std::sqrt(sum);
      const double along = best_gradient / (2 * kStepPx);
      rays[k].radial = across_gradient <= kMaxSkew * along;
    }
  }
  return rays;
}

}  // namespace

int RimRayCount(double radius) { return std::clamp(static_cast<int>(2 * M_PI * radius / kRaySpacingPx), 24, 720); }

namespace {

std::vector<RayEdge> CastRays(const cv::Mat& image, const Circle& c, double half) {
  return image.channels() == 3 ? CastRaysIn<3>(image, c, half) : CastRaysIn<1>(image, c, half);
}

// The longest cyclic run of supported rays, small gaps allowed.
int LongestRun(const std::vector<bool>& supported) {
  const int n = static_cast<int>(supported.size());
  if (std::all_of(supported.begin(), supported.end(), [](bool s) { return s; })) return n;
  int best = 0;
  for (int start = 0; start < n; ++start) {
    if (!supported[start] || supported[(start + n - 1) % n]) continue;  // runs start after a gap
    int length = 0, gap = 0, last_supported = 0;
    for (int k = 0; k < n && gap <= std::max(kMaxGapRays, n / kGapShare); ++k) {
      if (supported[(start + k) % n]) {
        gap = 0;
        last_supported = k + 1;
      } else {
        ++gap;
      }
      length = last_supported;
    }
    best = std::max(best, length);
  }
  return best;
}

// Minor over major axis of the ellipse through the rim points: their
// distance from the circle's centre fitted, to first order, as an ellipse's
// r(θ) = R + a₁cos θ + b₁sin θ + A cos 2(θ − φ) (the first harmonic is a
// shifted centre); the half-axes are then R ± A. On part of a rim the
// circle fit absorbs some of an ellipse's flattening; the joint fit does not.
// A flattening within kFlatteningNoise standard errors of zero (a small or
// half-hidden rim on a noisy image) is not told from a circle: 1 then.
double AxisRatio(std::vector<Eigen::Vector2d> points, const Circle& c) {
  Eigen::Matrix<double, 5, 1> x = Eigen::Matrix<double, 5, 1>::Zero();
  double flattening_se = 0;
  // Twice: the second time without points far off the first fit (other edges in the band).
  for (int round = 0; round < 2; ++round) {
    const int n = static_cast<int>(points.size());
    if (n < 8) return 1.0;
    Eigen::MatrixXd design(n, 5);
    Eigen::VectorXd residual(n);
    for (int i = 0; i < n; ++i) {
      const Eigen::Vector2d d = points[i] - c.centre;
      const double theta = std::atan2(d.y(), d.x());
      design.row(i) << 1.0, std::cos(theta), std::sin(theta), std::cos(2 * theta), std::sin(2 * theta);
      residual(i) = d.norm() - c.radius;
    }
    const Eigen::LDLT<Eigen::Matrix<double, 5, 5>> solver(design.transpose() * design);
    x = solver.solve(design.transpose() * residual);
    if (!x.allFinite()) return 1.0;
    const Eigen::VectorXd off = residual - design * x;
    const double sigma2 = off.squaredNorm() / std::max(1, n - 5);
    const Eigen::Matrix<double, 5, 5> covariance = sigma2 * solver.solve(Eigen::Matrix<double, 5, 5>::Identity());
    flattening_se = std::sqrt(std::max(0.0, 0.5 * (covariance(3, 3) + covariance(4, 4))));
    if (round == 1) break;
    const double limit = std::max(0.5, 3.0 * RobustSigmaAboutZero(std::vector<double>(off.data(), off.data() + n)));
    std::vector<Eigen::Vector2d> kept;
    for (int i = 0; i < n; ++i) {
      if (std::abs(off(i)) <= limit) kept.push_back(points[i]);
    }
    points = std::move(kept);
  }
  const double radius = c.radius + x(0), flattening = std::hypot(x(3), x(4));
  if (flattening <= kFlatteningNoise * flattening_se || flattening < kMinFlatteningPx) return 1.0;
  return radius > flattening ? (radius - flattening) / (radius + flattening) : 0.0;
}

}  // namespace

std::optional<Circle> RefineOnRadialEdges(const cv::Mat& grey, const Circle& start, double early_reject) {
  auto sane = [&](const Circle& fit) {
    return std::isfinite(fit.radius) && fit.centre.allFinite() && fit.radius > 0.5 * start.radius &&
           fit.radius < 1.5 * start.radius && (fit.centre - start.centre).norm() < 0.5 * start.radius;
  };
  Circle c = start;
  std::vector<RayEdge> rays;
  std::vector<Eigen::Vector2d> points;
  std::vector<double> residuals;
  for (int round = 0; round < 2; ++round) {
    const Circle before = c;
    rays = CastRays(grey, c, std::max(3.0, 0.12 * c.radius));
    if (round == 0 && early_reject > 0) {
      // Candidates that clutter suggested: most of their rays find no
      // square-on edge near the circle, and they are dropped before fitting.
      int near = 0;
      for (const RayEdge& r : rays) near += r.found && r.radial && std::abs((r.point - c.centre).norm() - c.radius) <= 2.0;
      if (near < early_reject * rays.size()) return std::nullopt;
    }
    points.clear();
    for (const RayEdge& r : rays) {
      if (r.found) points.push_back(r.point);
    }
    if (points.size() < 8) return std::nullopt;
    // Fit, drop points far off (other edges crossing the band), fit again.
    c = RefineCircle(points, c);
    if (!sane(c)) return std::nullopt;
    residuals.clear();
    for (const auto& p : points) residuals.push_back(std::abs((p - c.centre).norm() - c.radius));
    const double limit = std::max(0.75, 3.0 * RobustSigmaAboutZero(residuals));
    std::vector<Eigen::Vector2d> kept;
    for (size_t i = 0; i < points.size(); ++i) {
      if (residuals[i] <= limit) kept.push_back(points[i]);
    }
    if (kept.size() < 8) return std::nullopt;
    c = RefineCircle(kept, c);
    if (!sane(c)) return std::nullopt;
    // Re-casting the rays only matters when the circle moved.
    if ((c.centre - before.centre).norm() + std::abs(c.radius - before.radius) < 0.05) break;
  }
  // Support: rays whose edge lies on the circle, square-on. On a background
  // that varies, a rim is darker than its surround on one side and lighter on
  // another, so either polarity counts as long as it changes only a few times
  // around the rim; where it keeps changing (edges of texture that happen to
  // lie on a circle), only the dominant polarity counts.
  const double tolerance = std::max(kOnRimPx, kOnRimShare * c.radius);
  std::vector<bool> on_rim(rays.size());
  int positive = 0, negative = 0;
  for (size_t k = 0; k < rays.size(); ++k) {
    on_rim[k] = rays[k].found && rays[k].radial && std::abs((rays[k].point - c.centre).norm() - c.radius) <= tolerance;
    if (on_rim[k] && rays[k].polarity != 0) (rays[k].polarity > 0 ? positive : negative)++;
  }
  int switches = 0, last = 0, first = 0;
  for (size_t k = 0; k < rays.size(); ++k) {
    if (!on_rim[k] || rays[k].polarity == 0) continue;
    if (first == 0) first = rays[k].polarity;
    switches += last != 0 && rays[k].polarity != last;
    last = rays[k].polarity;
  }
  switches += last != 0 && first != last;  // around the rim
  const bool both = switches <= kSwitchShare * (positive + negative);
  const int dominant = positive >= negative ? 1 : -1;
  std::vector<bool> supported(rays.size());
  std::vector<Eigen::Vector2d> rim;
  int count = 0;
  for (size_t k = 0; k < rays.size(); ++k) {
    supported[k] = on_rim[k] && (both || rays[k].polarity == dominant || rays[k].polarity == 0);
    count += supported[k];
    if (supported[k]) rim.push_back(rays[k].point);
  }
  c.axis_ratio = AxisRatio(rim, c);
  c.support = count;
  c.score = static_cast<double>(count) / rays.size();
  c.longest_arc = static_cast<double>(LongestRun(supported)) / rays.size();
  return c;
}

std::vector<double> RimSupportBySector(const cv::Mat& grey, const Circle& circle, int sectors) {
  std::vector<double> support(sectors, 0.0), rays_in(sectors, 0.0);
  const std::vector<RayEdge> rays = CastRays(grey, circle, std::max(3.0, 0.12 * circle.radius));
  const double tolerance = std::max(kOnRimPx, kOnRimShare * circle.radius);
  const int n = static_cast<int>(rays.size());
  for (int k = 0; k < n; ++k) {
    const int sector = k * sectors / n;
    rays_in[sector] += 1.0;
    support[sector] += rays[k].found && rays[k].radial && std::abs((rays[k].point - circle.centre).norm() - circle.radius) <= tolerance;
  }
  for (int u = 0; u < sectors; ++u) support[u] = rays_in[u] > 0 ? support[u] / rays_in[u] : 0.0;
  return support;
}

}  // namespace monosl::circles
