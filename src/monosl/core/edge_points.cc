#include "monosl/core/edge_points.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

namespace monosl {

std::vector<Eigen::Vector2d> EdgePointsAlong(const cv::Mat& f, const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                                             const Eigen::Vector2d& dark_side, double contrast,
                                             const EdgeSampling& sampling,
                                             const std::function<bool(const Eigen::Vector2d&)>& skip) {
  std::vector<Eigen::Vector2d> points;
  const double length = (b - a).norm();
  if (length < 1e-9) return points;
  const Eigen::Vector2d along = (b - a) / length;
  Eigen::Vector2d normal(-along.y(), along.x());
  if (normal.dot(dark_side - a) > 0) normal = -normal;  // from the dark side to the light side
  const int half = sampling.profile_half_px, n = 2 * half + 1;
  std::vector<double> profile(n);
  for (double s = sampling.end_margin * length; s <= (1 - sampling.end_margin) * length; s += sampling.step_px) {
    const Eigen::Vector2d c = a + s * along;
    if (skip && skip(c)) continue;
    bool inside = true;
    for (int k = 0; k < n && inside; ++k) {
      profile[k] = SampleBilinear(f, c.x() + (k - half) * normal.x(), c.y() + (k - half) * normal.y());
      inside = std::isfinite(profile[k]);
    }
    if (!inside) continue;
    const double dark = (profile[0] + profile[1] + profile[2]) / 3.0;
    const double light = (profile[n - 1] + profile[n - 2] + profile[n - 3]) / 3.0;
    if (light - dark < sampling.min_contrast * contrast) continue;
    const double level = 0.5 * (dark + light);
    // The crossing nearest the profile's middle (the side's course).
    double best_t = NAN;
    for (int k = 0; k + 1 < n; ++k) {
      if (profile[k] < level && profile[k + 1] >= level) {
        const double t = k - half + (level - profile[k]) / (profile[k + 1] - profile[k]);
        if (!std::isfinite(best_t) || std::abs(t) < std::abs(best_t)) best_t = t;
      }
    }
    if (std::isfinite(best_t)) points.push_back(c + best_t * normal);
  }
  return points;
}

namespace {

ImageLine TotalLeastSquares(const std::vector<Eigen::Vector2d>& points) {
  ImageLine line;
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const auto& p : points) mean += p;
  mean /= static_cast<double>(points.size());
  Eigen::Matrix2d scatter = Eigen::Matrix2d::Zero();
  for (const auto& p : points) scatter += (p - mean) * (p - mean).transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eigen(scatter);
  line.direction = eigen.eigenvectors().col(1).normalized();
  const Eigen::Vector2d normal(-line.direction.y(), line.direction.x());
  line.centroid = mean;
  line.homogeneous = Eigen::Vector3d(normal.x(), normal.y(), -normal.dot(mean));
  double lo = 0, hi = 0, sum = 0;
  for (const auto& p : points) {
    const double s = (p - mean).dot(line.direction);
    lo = std::min(lo, s);
    hi = std::max(hi, s);
    sum += std::pow(normal.dot(p - mean), 2);
  }
  line.length_px = hi - lo;
  line.count = static_cast<int>(points.size());
  line.rms_px = std::sqrt(sum / points.size());
  return line;
}

}  // namespace

std::optional<ImageLine> FitImageLine(const std::vector<Eigen::Vector2d>& pixels, const PinholeCamera& camera,
                                      double reject_sigma, int min_points) {
  std::vector<Eigen::Vector2d> points;
  points.reserve(pixels.size());
  for (const Eigen::Vector2d& p : pixels) {
    const auto u = camera.UndistortPixel(p);
    if (u) points.push_back(*u);
  }
  if (static_cast<int>(points.size()) < std::max(2, min_points)) return std::nullopt;
  ImageLine line = TotalLeastSquares(points);
  const double limit = std::max(reject_sigma * line.rms_px, 0.3);
  std::vector<Eigen::Vector2d> kept;
  kept.reserve(points.size());
  for (const auto& p : points) {
    if (std::abs(line.homogeneous.dot(Eigen::Vector3d(p.x(), p.y(), 1))) <= limit) kept.push_back(p);
  }
  if (kept.size() != points.size()) {
    if (static_cast<int>(kept.size()) < std::max(2, min_points)) return std::nullopt;
    line = TotalLeastSquares(kept);
  }
  if (line.length_px <= 0) return std::nullopt;
  return line;
}

std::optional<Eigen::Vector2d> Intersect(const Eigen::Vector3d& line_a, const Eigen::Vector3d& line_b) {
  const Eigen::Vector3d x = line_a.cross(line_b);
  if (std::abs(x.z()) < 1e-12 * x.head<2>().norm() || x.norm() == 0) return std::nullopt;
  return Eigen::Vector2d(x.x() / x.z(), x.y() / x.z());
}

}  // namespace monosl
