#include "monosl/circles/circle_geometry.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

namespace monosl::circles {

std::optional<Circle> CircleThroughThreePoints(const Eigen::Vector2d& p1, const Eigen::Vector2d& p2, const Eigen::Vector2d& p3) {
  // Eq. 3-12 … 3-15: Cramer's rule on the perpendicular bisectors.
  const double denominator = 4.0 * ((p2.x() - p1.x()) * (p3.y() - p1.y()) - (p3.x() - p1.x()) * (p2.y() - p1.y()));
  const double scale = (p2 - p1).squaredNorm() + (p3 - p1).squaredNorm();
  if (std::abs(denominator) < 1e-9 * std::max(1.0, scale)) return std::nullopt;
  const double s1 = p1.squaredNorm(), s2 = p2.squaredNorm(), s3 = p3.squaredNorm();
  const double det_a = (s2 - s1) * 2.0 * (p3.y() - p1.y()) - (s3 - s1) * 2.0 * (p2.y() - p1.y());
  const double det_b = 2.0 * (p2.x() - p1.x()) * (s3 - s1) - 2.0 * (p3.x() - p1.x()) * (s2 - s1);
  Circle c;
  c.centre = Eigen::Vector2d(det_a / denominator, det_b / denominator);
  c.radius = (c.centre - p1).norm();  // eq. 3-16
  return c;
}

Circle RefineCircle(const std::vector<Eigen::Vector2d>& points, Circle c, int iterations) {
  for (int it = 0; it < iterations; ++it) {
    Eigen::Matrix3d jtj = Eigen::Matrix3d::Zero();
    Eigen::Vector3d jtr = Eigen::Vector3d::Zero();
    for (const Eigen::Vector2d& p : points) {
      const Eigen::Vector2d d = p - c.centre;
      const double distance = d.norm();
      if (distance < 1e-12) continue;
      const Eigen::Vector3d j(-d.x() / distance, -d.y() / distance, -1.0);  // ∂(|p − c| − r)/∂(cx, cy, r)
      const double r = distance - c.radius;
      jtj += j * j.transpose();
      jtr += j * r;
    }
    const Eigen::Vector3d step = jtj.ldlt().solve(-jtr);
    if (!step.allFinite()) break;
    c.centre += step.head<2>();
    c.radius += step.z();
    if (step.squaredNorm() < 1e-8) break;
  }
  return c;
}

std::optional<Circle> FitCircle(const std::vector<Eigen::Vector2d>& points, double* rms, bool geometric) {
  if (points.size() < 3) return std::nullopt;
  // Kåsa: x² + y² + D x + E y + F = 0 by linear least squares, centred for conditioning.
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const auto& p : points) mean += p;
  mean /= static_cast<double>(points.size());
  Eigen::Matrix3d ata = Eigen::Matrix3d::Zero();
  Eigen::Vector3d atb = Eigen::Vector3d::Zero();
  for (const auto& p : points) {
    const Eigen::Vector2d q = p - mean;
    const Eigen::Vector3d a(q.x(), q.y(), 1.0);
    ata += a * a.transpose();
    atb += a * -(q.squaredNorm());
  }
  const Eigen::Vector3d x = ata.ldlt().solve(atb);
  if (!x.allFinite()) return std::nullopt;
  Circle c;
  c.centre = mean + Eigen::Vector2d(-0.5 * x[0], -0.5 * x[1]);
  const double r2 = 0.25 * (x[0] * x[0] + x[1] * x[1]) - x[2];
  if (!(r2 > 0)) return std::nullopt;
  c.radius = std::sqrt(r2);
  if (geometric) c = RefineCircle(points, c);
  if (!std::isfinite(c.radius) || c.radius <= 0) return std::nullopt;
  if (rms) {
    double sum = 0;
    for (const auto& p : points) sum += std::pow((p - c.centre).norm() - c.radius, 2);
    *rms = std::sqrt(sum / points.size());
  }
  return c;
}

std::vector<Eigen::Vector2i> MidpointCircle(const Eigen::Vector2d& centre, double radius) {
  const int cx = static_cast<int>(std::floor(centre.x() + 0.5)), cy = static_cast<int>(std::floor(centre.y() + 0.5));
  const int r = std::max(1, static_cast<int>(radius + 0.5));
  std::vector<Eigen::Vector2i> octant;
  int x = r, y = 0, error = 1 - r;
  while (x >= y) {
    octant.emplace_back(x, y);
    ++y;
    if (error < 0) {
      error += 2 * y + 1;
    } else {
      --x;
      error += 2 * (y - x) + 1;
    }
  }
  // Eight symmetric copies; on the octant borders (y = 0, x = y) two copies
  // coincide, so those take only the four distinct ones.
  std::vector<Eigen::Vector2i> out;
  out.reserve(octant.size() * 8);
  for (const auto& p : octant) {
    const int a = p.x(), b = p.y();
    if (b == 0) {
      for (const auto& q : {Eigen::Vector2i(a, 0), Eigen::Vector2i(0, a), Eigen::Vector2i(-a, 0), Eigen::Vector2i(0, -a)}) out.push_back(q);
    } else if (a == b) {
      for (const auto& q : {Eigen::Vector2i(a, a), Eigen::Vector2i(-a, a), Eigen::Vector2i(-a, -a), Eigen::Vector2i(a, -a)}) out.push_back(q);
    } else {
      for (const auto& q : {Eigen::Vector2i(a, b), Eigen::Vector2i(b, a), Eigen::Vector2i(-b, a), Eigen::Vector2i(-a, b),
                            Eigen::Vector2i(-a, -b), Eigen::Vector2i(-b, -a), Eigen::Vector2i(b, -a), Eigen::Vector2i(a, -b)}) {
        out.push_back(q);
      }
    }
  }
  for (auto& q : out) q += Eigen::Vector2i(cx, cy);
  return out;
}

namespace {

void Simplify(const std::vector<Eigen::Vector2d>& c, int first, int last, double epsilon, std::vector<int>* keep) {
  // Points first..last (indices modulo the contour size) against the chord first → last.
  const int n = static_cast<int>(c.size());
  const Eigen::Vector2d a = c[first % n], b = c[last % n];
  const Eigen::Vector2d chord = b - a;
  const double length = chord.norm();
  double worst = -1;
  int at = -1;
  for (int i = first + 1; i < last; ++i) {
    const Eigen::Vector2d d = c[i % n] - a;
    const double distance = length > 1e-12 ? std::abs(chord.x() * d.y() - chord.y() * d.x()) / length : d.norm();
    if (distance > worst) {
      worst = distance;
      at = i;
    }
  }
  if (at < 0 || worst <= epsilon) return;
  Simplify(c, first, at, epsilon, keep);
  keep->push_back(at % n);
  Simplify(c, at, last, epsilon, keep);
}

}  // namespace

std::vector<int> DouglasPeuckerClosed(const std::vector<Eigen::Vector2d>& contour, double epsilon) {
  const int n = static_cast<int>(contour.size());
  if (n < 3) {
    std::vector<int> all(n);
    for (int i = 0; i < n; ++i) all[i] = i;
    return all;
  }
  // Start from point 0 and the point farthest from it, then simplify both halves.
  int far = 0;
  for (int i = 1; i < n; ++i) {
    if ((contour[i] - contour[0]).squaredNorm() > (contour[far] - contour[0]).squaredNorm()) far = i;
  }
  std::vector<int> keep = {0};
  Simplify(contour, 0, far, epsilon, &keep);
  keep.push_back(far);
  Simplify(contour, far, n, epsilon, &keep);
  return keep;
}

}  // namespace monosl::circles
