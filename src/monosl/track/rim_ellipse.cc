#include "monosl/track/rim_ellipse.h"

#include <opencv2/imgproc.hpp>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>
#include <vector>

#include "monosl/core/bilinear.h"

namespace monosl::track {
namespace {

constexpr double kStepPx = 0.5;            // sampling step along a ray
constexpr double kRaySpacingPx = 2.5;      // rays this far apart along the rim
constexpr double kMinChange = 6.0;         // colour change (8-bit levels per pixel, all channels) for an edge to count
constexpr double kInsideLikelihood = 0.35;  // the target's colour just inside an edge …
constexpr double kMinDrop = 0.2;           // … and this much less of it just outside
constexpr double kAcrossPx = 1.5;          // inside and outside are sampled this far from the edge
constexpr int kIterations = 80;            // RANSAC samples
constexpr double kOnRimPx = 1.0, kOnRimShare = 0.05;  // an edge within max(1 px, 5 % of the radius) of the ellipse supports it

// The edge point along one ray, if there is one.
std::optional<Eigen::Vector2d> RayEdge(const cv::Mat& image, const cv::Mat& likelihood, const Eigen::Vector2d& centre, double direction,
                                       double from, double to) {
  const double ux = std::cos(direction), uy = std::sin(direction);
  const double max_x = image.cols - 1.001, max_y = image.rows - 1.001;
  // Clip the ray to the image.
  for (; to > from; to -= kStepPx) {
    const double x = centre.x() + (to + kAcrossPx) * ux, y = centre.y() + (to + kAcrossPx) * uy;
    if (x >= 0 && y >= 0 && x <= max_x && y <= max_y) break;
  }
  const double first = from - kAcrossPx, last = to + kAcrossPx;
  const double x0 = centre.x() + first * ux, y0 = centre.y() + first * uy, x1 = centre.x() + last * ux, y1 = centre.y() + last * uy;
  if (std::min(x0, x1) < 0 || std::min(y0, y1) < 0 || std::max(x0, x1) > max_x || std::max(y0, y1) > max_y) return std::nullopt;
  const int samples = static_cast<int>((last - first) / kStepPx) + 1;
  const int across = static_cast<int>(std::lround(kAcrossPx / kStepPx));
  if (samples < 2 * across + 3) return std::nullopt;
  thread_local std::vector<float> colour, inside;
  colour.resize(3 * static_cast<size_t>(samples));
  inside.resize(samples);
  for (int i = 0; i < samples; ++i) {
    const double x = x0 + i * kStepPx * ux, y = y0 + i * kStepPx * uy;
    SampleChannels<uint8_t, 3>(image, x, y, &colour[3 * static_cast<size_t>(i)]);
    if (!likelihood.empty()) SampleChannels<uint8_t, 1>(likelihood, x, y, &inside[i]);
  }
  auto change = [&](int i) {  // |colour[i + 1] − colour[i − 1]|, per pixel of the ray
    float sum = 0;
    for (int c = 0; c < 3; ++c) {
      const float d = colour[3 * static_cast<size_t>(i + 1) + c] - colour[3 * static_cast<size_t>(i - 1) + c];
      sum += d * d;
    }
    return std::sqrt(sum) / static_cast<float>(2 * kStepPx);
  };
  int best = -1;
  float best_score = 0, best_change = 0;
  for (int i = across + 1; i + across + 1 < samples; ++i) {
    const float g = change(i);
    if (g < kMinChange) continue;
    float score = g;
    if (!likelihood.empty()) {
      const float in = inside[i - across] / 255.0f, out = inside[i + across] / 255.0f;
      if (in < kInsideLikelihood || in - out < kMinDrop) continue;
      score *= in - out;
    }
    if (score > best_score) {
      best_score = score;
      best = i;
      best_change = g;
    }
  }
  if (best < 0) return std::nullopt;
  // Sub-pixel: the peak of a parabola through the change at and beside it.
  const float a = change(best - 1), c = change(best + 1);
  const float curvature = a - 2 * best_change + c;
  const double offset = curvature < 0 ? std::clamp(0.5 * (a - c) / curvature, -0.5, 0.5) : 0.0;
  return centre + (first + (best + offset) * kStepPx) * Eigen::Vector2d(ux, uy);
}

std::optional<Ellipse> FromRect(const cv::RotatedRect& r) {
  if (!std::isfinite(r.center.x) || !std::isfinite(r.center.y) || !(r.size.width > 0) || !(r.size.height > 0)) return std::nullopt;
  Ellipse e;
  e.centre = Eigen::Vector2d(r.center.x, r.center.y);
  const bool wide = r.size.width >= r.size.height;
  e.major = 0.5 * (wide ? r.size.width : r.size.height);
  e.minor = 0.5 * (wide ? r.size.height : r.size.width);
  e.angle = (r.angle + (wide ? 0.0 : 90.0)) * M_PI / 180.0;
  if (!std::isfinite(e.major) || !std::isfinite(e.minor)) return std::nullopt;
  return e;
}

double Distance(const Ellipse& e, const Eigen::Vector2d& p) {
  const Eigen::Vector2d d = p - e.centre;
  return d.norm() - e.RadiusAt(std::atan2(d.y(), d.x()));
}

int Inliers(const Ellipse& e, const std::vector<cv::Point2f>& points, std::vector<cv::Point2f>* kept = nullptr) {
  const double tolerance = std::max(kOnRimPx, kOnRimShare * e.major);
  int count = 0;
  if (kept) kept->clear();
  for (const cv::Point2f& p : points) {
    if (std::abs(Distance(e, Eigen::Vector2d(p.x, p.y))) > tolerance) continue;
    ++count;
    if (kept) kept->push_back(p);
  }
  return count;
}

}  // namespace

double Ellipse::RadiusAt(double direction) const {
  const double phi = direction - angle;
  const double b = minor * std::cos(phi), a = major * std::sin(phi);
  const double denominator = std::sqrt(b * b + a * a);
  return denominator > 0 ? major * minor / denominator : 0.0;
}

bool Ellipse::Contains(const Eigen::Vector2d& p, double scale) const {
  const Eigen::Vector2d d = p - centre;
  const double c = std::cos(angle), s = std::sin(angle);
  const double u = (c * d.x() + s * d.y()) / (scale * major), v = (-s * d.x() + c * d.y()) / (scale * minor);
  return u * u + v * v <= 1.0;
}

RimFit FitRim(const cv::Mat& image, const cv::Mat& likelihood, const Eigen::Vector2d& centre, const Ellipse& expected) {
  RimFit fit;
  if (image.type() != CV_8UC3 || !(expected.major > 1) || (!likelihood.empty() && likelihood.size() != image.size())) return fit;
  const int rays = std::clamp(static_cast<int>(2 * M_PI * expected.major / kRaySpacingPx), 24, 160);
  std::vector<cv::Point2f> points;
  for (int k = 0; k < rays; ++k) {
    const double direction = 2 * M_PI * k / rays;
    Ellipse around = expected;
    around.centre = centre;
    const double from = std::max(2.0, 0.45 * around.RadiusAt(direction)), to = 1.4 * expected.major + 2.0;
    if (const auto p = RayEdge(image, likelihood, centre, direction, from, to)) points.emplace_back(static_cast<float>(p->x()), static_cast<float>(p->y()));
  }
  if (static_cast<int>(points.size()) < std::max(8, rays / 4)) return fit;
  // An ellipse of about the target's size, near where it was looked for.
  auto plausible = [&](const Ellipse& e) {
    return e.major >= 0.6 * expected.major && e.major <= 1.6 * expected.major && e.minor >= 0.3 * e.major &&
           (e.centre - centre).norm() <= 0.7 * expected.major + 3.0;
  };
  std::optional<Ellipse> best;
  int best_inliers = 0;
  auto consider = [&](const std::vector<cv::Point2f>& sample) {
    const std::optional<Ellipse> e = FromRect(cv::fitEllipseDirect(sample));
    if (!e || !plausible(*e)) return;
    const int inliers = Inliers(*e, points);
    if (inliers > best_inliers) {
      best_inliers = inliers;
      best = e;
    }
  };
  consider(points);  // no outliers: one fit through them all
  uint64_t state = 0x9E3779B97F4A7C15ull;  // a fixed sequence: the same frame gives the same ellipse
  std::vector<cv::Point2f> sample(5);
  const int n = static_cast<int>(points.size());
  for (int it = 0; it < kIterations && best_inliers < 0.9 * n; ++it) {
    int chosen[5];
    for (int j = 0; j < 5; ++j) {
      bool repeated;
      do {
        state = state * 6364136223846793005ull + 1442695040888963407ull;
        chosen[j] = static_cast<int>((state >> 33) % static_cast<uint64_t>(n));
        repeated = std::find(chosen, chosen + j, chosen[j]) != chosen + j;
      } while (repeated);
      sample[j] = points[chosen[j]];
    }
    consider(sample);
  }
  if (!best) return fit;
  // Refined on its inliers, twice.
  std::vector<cv::Point2f> kept;
  for (int round = 0; round < 2; ++round) {
    if (Inliers(*best, points, &kept) < 6) break;
    const std::optional<Ellipse> refined = FromRect(cv::fitEllipseDirect(kept));
    if (!refined || !plausible(*refined)) break;
    best = refined;
  }
  fit.ellipse = *best;
  fit.support = static_cast<double>(Inliers(*best, points)) / rays;
  fit.ok = true;
  return fit;
}

}  // namespace monosl::track
