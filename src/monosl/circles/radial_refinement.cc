#include "monosl/circles/radial_refinement.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include "monosl/circles/circle_geometry.h"
#include "monosl/core/statistics.h"
#include "monosl/core/units.h"

namespace monosl::circles {
namespace {

constexpr double kStepPx = 0.5;           // sampling step along a ray
constexpr double kRaySpacingPx = 2.0;     // rays this far apart along the rim
constexpr double kMinEdgeGradient = 3.0;  // grey levels per pixel for an edge to count
constexpr double kOnRimPx = 0.6;          // an edge this close to the circle supports it (sub-pixel edges scatter ~0.1 px) …
constexpr double kOnRimShare = 0.05;      // … or this share of the radius (real round objects are not perfect circles)
constexpr int kMaxGapRays = 2;            // an unbroken arc may skip this many rays
constexpr double kFlatteningNoise = 3.0;  // standard errors a rim's flattening must exceed to count …
constexpr double kMinFlatteningPx = 0.35; // … and pixels (a small rim's pixel grid, blur and JPEG blocks flatten it that much)
// A rim point's gradient must point along its ray within this angle: the
// sides of a small square or an ellipse meet some rays at the right
// distance, but not square-on.
const double kMaxSkew = std::tan(15.0 * kRadPerDeg);

struct RayEdge {
  bool found = false;
  Eigen::Vector2d point{0, 0};
  int polarity = 0;  // +1: brighter outside, −1: darker outside
  bool radial = false;  // the gradient there points along the ray
};

float Bilinear(const cv::Mat& grey, double x, double y) {
  const int x0 = static_cast<int>(x), y0 = static_cast<int>(y);
  const float fx = static_cast<float>(x - x0), fy = static_cast<float>(y - y0);
  const float* row0 = grey.ptr<float>(y0) + x0;
  const float* row1 = grey.ptr<float>(y0 + 1) + x0;
  return (1 - fy) * ((1 - fx) * row0[0] + fx * row0[1]) + fy * ((1 - fx) * row1[0] + fx * row1[1]);
}

// Unit ray directions for n rays, computed once per n.
const std::vector<Eigen::Vector2d>& Directions(int n) {
  thread_local std::vector<std::vector<Eigen::Vector2d>> cache(721);
  std::vector<Eigen::Vector2d>& d = cache[n];
  if (d.empty()) {
    for (int k = 0; k < n; ++k) d.emplace_back(std::cos(2 * M_PI * k / n), std::sin(2 * M_PI * k / n));
  }
  return d;
}

std::vector<RayEdge> CastRays(const cv::Mat& grey, const Circle& c, double half) {
  const int n = std::clamp(static_cast<int>(2 * M_PI * c.radius / kRaySpacingPx), 24, 720);
  const std::vector<Eigen::Vector2d>& directions = Directions(n);
  const int samples = static_cast<int>(2 * half / kStepPx) + 1;
  std::vector<RayEdge> rays(n);
  std::vector<float> value(samples);
  const double max_x = grey.cols - 1.001, max_y = grey.rows - 1.001;
  for (int k = 0; k < n; ++k) {
    const double ux = directions[k].x(), uy = directions[k].y();
    const double r0 = c.radius - half, r1 = c.radius + half;
    const double xa = c.centre.x() + r0 * ux, ya = c.centre.y() + r0 * uy;
    const double xb = c.centre.x() + r1 * ux, yb = c.centre.y() + r1 * uy;
    if (std::min(xa, xb) < 0 || std::min(ya, yb) < 0 || std::max(xa, xb) > max_x || std::max(ya, yb) > max_y) continue;
    for (int i = 0; i < samples; ++i) value[i] = Bilinear(grey, xa + i * kStepPx * ux, ya + i * kStepPx * uy);
    int best = -1;
    float best_gradient = static_cast<float>(kMinEdgeGradient * 2 * kStepPx);
    for (int i = 1; i + 1 < samples; ++i) {
      const float g = std::abs(value[i + 1] - value[i - 1]);
      if (g > best_gradient) {
        best_gradient = g;
        best = i;
      }
    }
    if (best < 2 || best > samples - 3) continue;  // the strongest edge must lie inside the band
    const float a = std::abs(value[best] - value[best - 2]), b = best_gradient, d = std::abs(value[best + 2] - value[best]);
    const float curvature = a - 2 * b + d;
    const double offset = curvature < 0 ? 0.5 * (a - d) / curvature : 0.0;
    rays[k].found = true;
    rays[k].point = c.centre + (r0 + (best + offset) * kStepPx) * Eigen::Vector2d(ux, uy);
    rays[k].polarity = value[best + 1] > value[best - 1] ? 1 : -1;
    // The gradient across the ray, one pixel either side of the edge point.
    const Eigen::Vector2d& p = rays[k].point;
    const double tx = p.x() - uy, ty = p.y() + ux, sx = p.x() + uy, sy = p.y() - ux;
    if (std::min(tx, sx) >= 0 && std::min(ty, sy) >= 0 && std::max(tx, sx) <= max_x && std::max(ty, sy) <= max_y) {
      const double across = 0.5 * std::abs(Bilinear(grey, tx, ty) - Bilinear(grey, sx, sy));
      const double along = best_gradient / (2 * kStepPx);
      rays[k].radial = across <= kMaxSkew * along;
    }
  }
  return rays;
}

// The longest cyclic run of supported rays, small gaps allowed.
int LongestRun(const std::vector<bool>& supported) {
  const int n = static_cast<int>(supported.size());
  if (std::all_of(supported.begin(), supported.end(), [](bool s) { return s; })) return n;
  int best = 0;
  for (int start = 0; start < n; ++start) {
    if (!supported[start] || supported[(start + n - 1) % n]) continue;  // runs start after a gap
    int length = 0, gap = 0, last_supported = 0;
    for (int k = 0; k < n && gap <= kMaxGapRays; ++k) {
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
    std::vector<double> spread(n);
    for (int i = 0; i < n; ++i) spread[i] = std::abs(off(i));
    const double limit = std::max(0.5, 3.0 * 1.4826 * Median(spread));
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
    const double limit = std::max(0.75, 3.0 * 1.4826 * Median(residuals));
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
  // Support: rays whose edge lies on the circle with the dominant polarity.
  const double tolerance = std::max(kOnRimPx, kOnRimShare * c.radius);
  std::vector<bool> on_rim(rays.size());
  int positive = 0, negative = 0;
  for (size_t k = 0; k < rays.size(); ++k) {
    on_rim[k] = rays[k].found && std::abs((rays[k].point - c.centre).norm() - c.radius) <= tolerance;
    if (on_rim[k]) (rays[k].polarity > 0 ? positive : negative)++;
  }
  const int dominant = positive >= negative ? 1 : -1;
  std::vector<bool> supported(rays.size());
  std::vector<Eigen::Vector2d> rim;
  int count = 0;
  for (size_t k = 0; k < rays.size(); ++k) {
    supported[k] = on_rim[k] && rays[k].polarity == dominant && rays[k].radial;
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
