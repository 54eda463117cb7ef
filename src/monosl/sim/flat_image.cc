#include "monosl/sim/flat_image.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <algorithm>
#include <cmath>

#include "monosl/core/error.h"
#include "monosl/core/units.h"
#include "monosl/sim/random.h"

namespace monosl::sim {
namespace {

constexpr int kNoiseStream = 7;

// Smooth value noise in −1…1: hashed lattice values, bilinearly blended.
double ValueNoise(double x, double y, double cell, uint64_t seed) {
  const double u = x / cell, v = y / cell;
  const int64_t i = static_cast<int64_t>(std::floor(u)), j = static_cast<int64_t>(std::floor(v));
  const double fu = u - i, fv = v - j;
  const double su = fu * fu * (3 - 2 * fu), sv = fv * fv * (3 - 2 * fv);
  auto at = [&](int64_t a, int64_t b) { return 2.0 * HashToUnit(a, b, seed) - 1.0; };
  return (1 - sv) * ((1 - su) * at(i, j) + su * at(i + 1, j)) + sv * ((1 - su) * at(i, j + 1) + su * at(i + 1, j + 1));
}

// The point in the shape's own frame (axes along half_size).
Eigen::Vector2d ToShape(const FlatShape& s, const Eigen::Vector2d& p) {
  const double a = s.angle_deg * kRadPerDeg;
  const Eigen::Vector2d d = p - s.centre;
  return Eigen::Vector2d(std::cos(a) * d.x() + std::sin(a) * d.y(), -std::sin(a) * d.x() + std::cos(a) * d.y());
}

cv::Rect Bounds(const FlatShape& s, const cv::Size& size) {
  const double r = s.half_size.norm() + 0.5 * s.motion.norm() + 2.0;
  const int x0 = std::max(0, static_cast<int>(std::floor(s.centre.x() - r)));
  const int y0 = std::max(0, static_cast<int>(std::floor(s.centre.y() - r)));
  const int x1 = std::min(size.width, static_cast<int>(std::ceil(s.centre.x() + r)) + 1);
  const int y1 = std::min(size.height, static_cast<int>(std::ceil(s.centre.y() + r)) + 1);
  return x1 > x0 && y1 > y0 ? cv::Rect(x0, y0, x1 - x0, y1 - y0) : cv::Rect();
}

}  // namespace

bool Inside(const FlatShape& s, const Eigen::Vector2d& point) {
  const Eigen::Vector2d q = ToShape(s, point);
  if (s.kind == FlatShape::Kind::kRectangle) return std::abs(q.x()) <= s.half_size.x() && std::abs(q.y()) <= s.half_size.y();
  return std::pow(q.x() / s.half_size.x(), 2) + std::pow(q.y() / s.half_size.y(), 2) <= 1.0;
}

cv::Mat RenderFlat(const FlatPicture& picture, const FlatCamera& camera, uint64_t seed) {
  if (picture.width < 8 || picture.height < 8 || picture.width > 8192 || picture.height > 8192) {
    throw Error("flat picture: width and height must be 8…8192 px");
  }
  if (camera.supersampling < 1 || camera.supersampling > 8) throw Error("flat picture: supersampling must be 1…8");
  if (camera.jpeg_quality < 0 || camera.jpeg_quality > 100) throw Error("flat picture: the JPEG quality must be 1…100, or 0 for none");
  cv::Mat image(picture.height, picture.width, CV_32FC3);
  for (int y = 0; y < image.rows; ++y) {
    cv::Vec3f* row = image.ptr<cv::Vec3f>(y);
    for (int x = 0; x < image.cols; ++x) {
      const double mottle = 1.0 + picture.texture_contrast *
                                      (0.7 * ValueNoise(x, y, picture.texture_cell_px, picture.texture_seed) +
                                       0.3 * ValueNoise(x, y, 0.25 * picture.texture_cell_px, picture.texture_seed + 1));
      for (int c = 0; c < 3; ++c) row[x][c] = static_cast<float>(picture.background[c] * mottle);
    }
  }
  const int n = camera.supersampling;
  for (const FlatShape& shape : picture.shapes) {
    const cv::Rect box = Bounds(shape, image.size());
    for (int y = box.y; y < box.y + box.height; ++y) {
      cv::Vec3f* row = image.ptr<cv::Vec3f>(y);
      for (int x = box.x; x < box.x + box.width; ++x) {
        // Each sample also stands for a moment of the exposure (stratified, scrambled by
        // position so that the times do not line up with the sample grid): motion blur.
        int inside = 0;
        for (int j = 0; j < n; ++j) {
          for (int i = 0; i < n; ++i) {
            const int slot = (i * n + j) * 11 % (n * n);  // 11 is prime to every n² here: each moment once
            const double t = (slot + 0.5) / (n * n) - 0.5;
            inside += Inside(shape, Eigen::Vector2d(x - 0.5 + (i + 0.5) / n, y - 0.5 + (j + 0.5) / n) - t * shape.motion);
          }
        }
        if (inside == 0) continue;
        const double coverage = static_cast<double>(inside) / (n * n);
        double shade = 1.0;
        if (shape.shading > 0 && shape.kind == FlatShape::Kind::kEllipse) {
          const Eigen::Vector2d q = ToShape(shape, Eigen::Vector2d(x, y));
          const double rho2 = std::min(1.0, std::pow(q.x() / shape.half_size.x(), 2) + std::pow(q.y() / shape.half_size.y(), 2));
          shade = 1.0 - shape.shading * (1.0 - std::sqrt(1.0 - rho2));  // Lambert-like fall-off to the rim
        }
        for (int c = 0; c < 3; ++c) row[x][c] = static_cast<float>((1 - coverage) * row[x][c] + coverage * shape.colour[c] * shade);
      }
    }
  }
  for (int y = 0; y < image.rows; ++y) {
    cv::Vec3f* row = image.ptr<cv::Vec3f>(y);
    for (int x = 0; x < image.cols; ++x) {
      for (int c = 0; c < 3; ++c) row[x][c] = static_cast<float>(row[x][c] * picture.illumination * picture.tint[c] * 255.0);
    }
  }
  if (camera.blur_sigma_px > 0) cv::GaussianBlur(image, image, cv::Size(0, 0), camera.blur_sigma_px);
  cv::Mat out(image.size(), CV_8UC3);
  for (int y = 0; y < image.rows; ++y) {
    Random random(seed, kNoiseStream * 1000003ull + y);
    const cv::Vec3f* in = image.ptr<cv::Vec3f>(y);
    cv::Vec3b* o = out.ptr<cv::Vec3b>(y);
    for (int x = 0; x < image.cols; ++x) {
      for (int c = 0; c < 3; ++c) {
        const double v = in[x][c] + (camera.noise_sigma > 0 ? camera.noise_sigma * random.Normal() : 0.0);
        o[x][c] = static_cast<uint8_t>(std::clamp(std::lround(v), 0L, 255L));
      }
    }
  }
  if (camera.jpeg_quality > 0) {
    std::vector<uint8_t> bytes;
    cv::imencode(".jpg", out, bytes, {cv::IMWRITE_JPEG_QUALITY, camera.jpeg_quality});
    out = cv::imdecode(bytes, cv::IMREAD_COLOR);
  }
  return out;
}

double VisibleRimFraction(const FlatPicture& picture, size_t index) {
  const FlatShape& s = picture.shapes.at(index);
  const double a = s.angle_deg * kRadPerDeg;
  constexpr int kSamples = 360;
  int visible = 0;
  for (int k = 0; k < kSamples; ++k) {
    const double t = 2.0 * M_PI * k / kSamples;
    const Eigen::Vector2d local(s.half_size.x() * std::cos(t), s.half_size.y() * std::sin(t));
    const Eigen::Vector2d p = s.centre + Eigen::Vector2d(std::cos(a) * local.x() - std::sin(a) * local.y(),
                                                         std::sin(a) * local.x() + std::cos(a) * local.y());
    if (p.x() < 0 || p.y() < 0 || p.x() > picture.width - 1 || p.y() > picture.height - 1) continue;
    bool covered = false;
    for (size_t j = index + 1; j < picture.shapes.size() && !covered; ++j) covered = Inside(picture.shapes[j], p);
    visible += !covered;
  }
  return static_cast<double>(visible) / kSamples;
}

}  // namespace monosl::sim
