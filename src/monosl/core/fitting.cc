#include "monosl/core/fitting.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <random>

#include "monosl/core/option_check.h"
#include "monosl/core/statistics.h"

namespace monosl {
namespace {

constexpr size_t kScoringSample = 1500;

// Centroid and scatter matrix of a subset of points.
void Moments(const std::vector<Eigen::Vector3d>& points, const std::vector<int>* subset, Eigen::Vector3d* centroid,
             Eigen::Matrix3d* scatter) {
  const size_t n = subset ? subset->size() : points.size();
  *centroid = Eigen::Vector3d::Zero();
  for (size_t i = 0; i < n; ++i) *centroid += points[subset ? (*subset)[i] : i];
  *centroid /= static_cast<double>(n);
  *scatter = Eigen::Matrix3d::Zero();
  for (size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d d = points[subset ? (*subset)[i] : i] - *centroid;
    *scatter += d * d.transpose();
  }
}

PlaneFit FitSubset(const std::vector<Eigen::Vector3d>& points, const std::vector<int>* subset) {
  PlaneFit fit;
  const size_t n = subset ? subset->size() : points.size();
  if (n < 3) return fit;
  Eigen::Vector3d centroid;
  Eigen::Matrix3d scatter;
  Moments(points, subset, &centroid, &scatter);
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(scatter);
  // Degenerate (collinear) when the two larger spreads are not both present.
  if (eigen.eigenvalues()[1] <= 1e-12 * std::max(1.0, eigen.eigenvalues()[2])) return fit;
  fit.plane = Plane::ThroughPoint(eigen.eigenvectors().col(0), centroid);
  double sum2 = 0;
  for (size_t i = 0; i < n; ++i) {
    const int index = subset ? (*subset)[i] : static_cast<int>(i);
    const double d = std::abs(fit.plane.SignedDistance(points[index]));
    sum2 += d * d;
    fit.peak_mm = std::max(fit.peak_mm, d);
    fit.inliers.push_back(index);
  }
  fit.rms_mm = std::sqrt(sum2 / n);
  fit.ok = true;
  return fit;
}

}  // namespace

PlaneFit FitPlane(const std::vector<Eigen::Vector3d>& points) { return FitSubset(points, nullptr); }

PlaneFit FitPlaneRobust(const std::vector<Eigen::Vector3d>& points, double inlier_mm, int iterations, uint64_t seed) {
  PlaneFit best;
  if (points.size() < 3) return best;
  std::mt19937_64 random(seed);
  std::uniform_int_distribution<size_t> pick(0, points.size() - 1);
  // Hypotheses are scored on a fixed random sample: as good a vote, far cheaper.
  std::vector<Eigen::Vector3d> sample;
  if (points.size() > kScoringSample) {
    for (size_t i = 0; i < kScoringSample; ++i) sample.push_back(points[pick(random)]);
  }
  const std::vector<Eigen::Vector3d>& voters = sample.empty() ? points : sample;
  size_t best_count = 0;
  Plane best_plane;
  for (int it = 0; it < iterations; ++it) {
    const Eigen::Vector3d& a = points[pick(random)];
    const Eigen::Vector3d& b = points[pick(random)];
    const Eigen::Vector3d& c = points[pick(random)];
    const Eigen::Vector3d normal = (b - a).cross(c - a);
    if (normal.norm() < 1e-9) continue;
    const Plane plane = Plane::ThroughPoint(normal, a);
    size_t count = 0;
    for (const Eigen::Vector3d& p : voters) count += std::abs(plane.SignedDistance(p)) <= inlier_mm;
    if (count > best_count) {
      best_count = count;
      best_plane = plane;
    }
  }
  if (best_count < 3) return best;
  // Least squares on the inliers until they stop changing.
  Plane plane = best_plane;
  std::vector<int> inliers;
  for (int round = 0; round < 10; ++round) {
    std::vector<int> next;
    for (size_t i = 0; i < points.size(); ++i) {
      if (std::abs(plane.SignedDistance(points[i])) <= inlier_mm) next.push_back(static_cast<int>(i));
    }
    if (next.size() < 3) break;
    const PlaneFit fit = FitSubset(points, &next);
    if (!fit.ok) break;
    best = fit;
    plane = fit.plane;
    if (next == inliers) break;
    inliers = std::move(next);
  }
  return best;
}

void RobustPlaneOptions::Check() const {
  const OptionCheck check("robust plane options");
  check.Rule(band_mm >= 0, "band_mm", band_mm, "≥ 0 (mm)");
  check.Rule(noise_factor > 0 && noise_factor <= 100, "noise_factor", noise_factor, "in (0, 100]");
  check.Rule(band_floor_mm >= 0, "band_floor_mm", band_floor_mm, "≥ 0 (mm)");
  check.Range("iterations", iterations, 1, 1e7);
}

RobustPlaneFit FitPlaneWithRefit(const std::vector<Eigen::Vector3d>& points, const RobustPlaneOptions& options) {
  options.Check();
  RobustPlaneFit out;
  if (points.size() < 3) {
    out.reason = "only " + std::to_string(points.size()) + " points, a plane needs three";
    return out;
  }
  const PlaneFit first = FitPlane(points);
  if (!first.ok) {
    out.status = RobustPlaneStatus::kOnOneLine;
    out.reason = "the points lie on one line";
    return out;
  }
  out.band_mm = options.band_mm;
  if (out.band_mm <= 0) {
    std::vector<double> residuals;
    residuals.reserve(points.size());
    for (const Eigen::Vector3d& p : points) residuals.push_back(first.plane.SignedDistance(p));
    out.band_mm = std::max(options.band_floor_mm, options.noise_factor * RobustSigmaAboutZero(residuals));
  }
  out.fit = FitPlaneRobust(points, out.band_mm, options.iterations, options.seed);
  if (!out.fit.ok) {
    out.status = RobustPlaneStatus::kNoConsensus;
    out.reason = "no plane holds three of the points within " + FormatNumber(out.band_mm) + " mm";
    return out;
  }
  if (out.fit.plane.offset < 0) out.fit.plane = out.fit.plane.Flipped();
  out.status = RobustPlaneStatus::kOk;
  return out;
}

LineFit FitLine(const std::vector<Eigen::Vector3d>& points) {
  LineFit fit;
  if (points.size() < 2) return fit;
  Eigen::Matrix3d scatter;
  Moments(points, nullptr, &fit.point, &scatter);
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(scatter);
  if (eigen.eigenvalues()[2] <= 0.0) return fit;
  fit.direction = eigen.eigenvectors().col(2).normalized();
  fit.rms_mm = std::sqrt(std::max(0.0, eigen.eigenvalues()[0] + eigen.eigenvalues()[1]) / points.size());
  fit.ok = true;
  return fit;
}

}  // namespace monosl
