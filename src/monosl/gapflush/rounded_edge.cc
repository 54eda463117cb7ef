#include "monosl/gapflush/rounded_edge.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>

#include "monosl/core/geometry.h"
#include "monosl/core/statistics.h"

namespace monosl::gapflush {
namespace {

constexpr double kSlideStepMm = 0.005;   // the sliding circle's step; least squares refines it
constexpr double kStrayFactor = 3.0;     // stripes whose arc rms exceeds this × the median are left out

struct ArcPoint {
  double u, w, s;
};

// The centre position c where most points lie on a circle of radius R
// centred at (c, R): thesis eq. 5-4's circle factor on the profile.
double SlideCircle(const std::vector<ArcPoint>& arc, double radius, double tolerance) {
  double low = 1e300, high = -1e300;
  for (const ArcPoint& q : arc) {
    low = std::min(low, q.u);
    high = std::max(high, q.u);
  }
  int best = -1;
  double sum = 0;
  int count = 0;
  for (double c = low - radius; c <= high + 1e-9; c += kSlideStepMm) {
    int score = 0;
    for (const ArcPoint& q : arc) score += q.u >= c - tolerance && std::abs(std::hypot(q.u - c, q.w - radius) - radius) < tolerance;
    if (score > best) {
      best = score;
      sum = c;
      count = 1;
    } else if (score == best) {
      sum += c;
      ++count;
    }
  }
  return sum / count;
}

// The edge's centre line across the stripes: c(s) = a + b·s.
struct CentreLine {
  double a = 0, b = 0;
  double At(double s) const { return a + b * s; }
};

// A point's distance from the circle of radius R about (c(s), R), or NaN
// when it is not on the arc (before the centre, or too far off).
double ArcResidual(const ArcPoint& q, const CentreLine& line, double radius, double tolerance) {
  const double c = line.At(q.s);
  const double r = std::hypot(q.u - c, q.w - radius) - radius;
  return q.u < c - tolerance || std::abs(r) > 2.0 * tolerance ? NAN : r;
}

// Gauss–Newton on the taken stripes' arc points; the slope only with two
// stripes or more. False when the points leave nothing to fit.
bool FitCentreLine(const std::vector<std::vector<ArcPoint>>& arcs, const std::vector<bool>& take, double radius, double tolerance,
                   CentreLine* line) {
  int stripes_taken = 0;
  for (bool t : take) stripes_taken += t;
  const bool with_slope = stripes_taken >= 2;
  for (int iteration = 0; iteration < 15; ++iteration) {
    Eigen::Matrix2d jtj = Eigen::Matrix2d::Zero();
    Eigen::Vector2d jtr = Eigen::Vector2d::Zero();
    for (size_t k = 0; k < arcs.size(); ++k) {
      if (!take[k]) continue;
      for (const ArcPoint& q : arcs[k]) {
        const double c = line->At(q.s);
        const double d = std::hypot(q.u - c, q.w - radius);
        const double r = d - radius;
        if (d < 1e-12 || q.u < c - tolerance || std::abs(r) > 2.0 * tolerance) continue;
        const Eigen::Vector2d j(-(q.u - c) / d, -(q.u - c) / d * q.s);
        jtj += j * j.transpose();
        jtr += j * r;
      }
    }
    Eigen::Vector2d delta = Eigen::Vector2d::Zero();
    if (with_slope && std::abs(jtj.determinant()) > 1e-12) {
      delta = -jtj.ldlt().solve(jtr);
    } else if (jtj(0, 0) > 0) {
      delta.x() = -jtr.x() / jtj(0, 0);
    } else {
      return false;
    }
    line->a += delta.x();
    line->b += delta.y();
    if (delta.norm() < 1e-8) break;
  }
  return true;
}

// Each stripe's arc rms about the line (NaN with fewer than three arc points).
std::vector<double> ArcRms(const std::vector<std::vector<ArcPoint>>& arcs, const CentreLine& line, double radius, double tolerance) {
  std::vector<double> rms(arcs.size(), NAN);
  for (size_t k = 0; k < arcs.size(); ++k) {
    double sum2 = 0;
    int m = 0;
    for (const ArcPoint& q : arcs[k]) {
      const double r = ArcResidual(q, line, radius, tolerance);
      if (std::isnan(r)) continue;
      sum2 += r * r;
      ++m;
    }
    if (m >= 3) rms[k] = std::sqrt(sum2 / m);
  }
  return rms;
}

}  // namespace

RoundedEdgeFit FitRoundedEdges(const std::vector<const std::vector<ProfilePoint>*>& profiles, const Plane& surface,
                               const Eigen::Vector3d& gapward, const Eigen::Vector3d& joint_direction, double radius,
                               const std::vector<Eigen::Vector3d>& edge_guesses, const std::vector<Plane>& laser_planes,
                               double surface_rms_mm) {
  const size_t n = profiles.size();
  RoundedEdgeFit fit;
  fit.outermost.assign(n, Eigen::Vector3d::Constant(NAN));
  fit.rms_mm.assign(n, std::numeric_limits<double>::quiet_NaN());
  fit.used.assign(n, false);
  if (n == 0) return fit;
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& g : edge_guesses) origin += g;
  origin = surface.Project(origin / static_cast<double>(n));
  const double w_min = std::max(0.015, 4.0 * surface_rms_mm);
  const double tolerance = std::max(0.01, 3.0 * surface_rms_mm);

  // Arc points per stripe, and each stripe's sliding-circle estimate.
  std::vector<std::vector<ArcPoint>> arcs(n);
  std::vector<double> slide(n, NAN), stripe_s(n, 0.0);
  for (size_t k = 0; k < n; ++k) {
    const double u_guess = (edge_guesses[k] - origin).dot(gapward);
    stripe_s[k] = (edge_guesses[k] - origin).dot(joint_direction);
    for (const ProfilePoint& p : *profiles[k]) {
      const Eigen::Vector3d d = p.laser - origin;
      const double u = d.dot(gapward), w = -surface.SignedDistance(p.laser);
      if (w >= w_min && w <= 0.9 * radius && std::abs(u - u_guess) <= 2.0 * radius + 1.0) {
        arcs[k].push_back({u, w, d.dot(joint_direction)});
      }
    }
    if (arcs[k].size() >= 4) slide[k] = SlideCircle(arcs[k], radius, tolerance);
  }

  // Joint least squares of the centre line over the stripes' arc points,
  // from the median sliding-circle estimate; the stripes that stray are left
  // out and the line fitted again, up to three times.
  std::vector<bool> take(n);
  std::vector<double> slides;
  for (size_t k = 0; k < n; ++k) {
    take[k] = std::isfinite(slide[k]);
    if (take[k]) slides.push_back(slide[k]);
  }
  if (slides.empty()) return fit;
  CentreLine line{Median(slides), 0.0};
  for (int round = 0; round < 3; ++round) {
    if (!FitCentreLine(arcs, take, radius, tolerance, &line)) return fit;
    fit.rms_mm = ArcRms(arcs, line, radius, tolerance);
    std::vector<double> rms_taken;
    for (size_t k = 0; k < n; ++k) {
      if (take[k] && std::isfinite(fit.rms_mm[k])) rms_taken.push_back(fit.rms_mm[k]);
    }
    if (rms_taken.empty()) return fit;
    const double limit = kStrayFactor * Median(rms_taken);
    bool changed = false;
    for (size_t k = 0; k < n; ++k) {
      const bool keep = std::isfinite(fit.rms_mm[k]) && fit.rms_mm[k] <= limit;
      changed = changed || keep != take[k];
      take[k] = keep;
    }
    if (!changed) break;
  }

  // Each stripe's outermost point: on the centre line plus R towards the gap,
  // moved along the edge onto its laser plane.
  const Eigen::Vector3d along = joint_direction + line.b * gapward;  // the edge line's own direction
  for (size_t k = 0; k < n; ++k) {
    fit.used[k] = take[k];
    const double c = line.At(stripe_s[k]);
    const Eigen::Vector3d outermost = origin + (c + radius) * gapward - radius * surface.normal + stripe_s[k] * joint_direction;
    if (const auto on_plane = LinePlaneIntersection(outermost, along, laser_planes[k])) fit.outermost[k] = *on_plane;
  }
  fit.ok = true;
  return fit;
}

}  // namespace monosl::gapflush
