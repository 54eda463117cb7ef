#include "monosl/core/camera.h"

#include <algorithm>
#include <Eigen/LU>
#include <cmath>
#include <limits>
#include <string>

#include "monosl/core/error.h"
#include "monosl/core/file_checks.h"

namespace monosl {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

bool AllowedCoefficientCount(size_t n) { return n == 0 || n == 4 || n == 5 || n == 8 || n == 12; }

// Reads row i of an N×C matrix (or N×1 C-channel one) of float/double as doubles.
template <int C>
Eigen::Matrix<double, C, 1> RowOf(const cv::Mat& m, int i) {
  Eigen::Matrix<double, C, 1> out;
  const bool is_double = m.depth() == CV_64F;
  for (int c = 0; c < C; ++c) {
    if (m.channels() == C) {
      out[c] = is_double ? m.ptr<double>(i)[c] : m.ptr<float>(i)[c];
    } else {
      out[c] = is_double ? m.at<double>(i, c) : m.at<float>(i, c);
    }
  }
  return out;
}

template <int C>
int BatchRows(const cv::Mat& m, const char* what) {
  const bool layout_ok = (m.channels() == 1 && m.cols == C) || (m.channels() == C && m.cols == 1);
  if (m.empty()) return 0;
  if (!layout_ok || (m.depth() != CV_32F && m.depth() != CV_64F)) {
    throw Error(std::string(what) + " must be an N×" + std::to_string(C) + " (or N×1, " +
                std::to_string(C) + "-channel) float or double matrix");
  }
  return m.rows;
}

}  // namespace

PinholeCamera::PinholeCamera(int width, int height, const Eigen::Matrix3d& camera_matrix,
                             std::vector<double> distortion)
    : width_(width), height_(height), k_(camera_matrix), distortion_(std::move(distortion)) {
  if (width <= 0 || height <= 0) {
    throw Error("camera: image size must be positive, got " + std::to_string(width) + "×" +
                std::to_string(height));
  }
  if (width > 1000000 || height > 1000000) throw Error("camera: the image size must be at most 1000000 px a side");
  if (static_cast<long long>(width) * height > kMaxImagePixels) {
    throw Error("camera: the image is " + std::to_string(width) + " × " + std::to_string(height) + " = " +
                std::to_string(static_cast<long long>(width) * height) + " pixels; at most " + std::to_string(kMaxImagePixels) +
                " (e.g. 16384 × 16384) are supported");
  }
  if (!k_.allFinite()) throw Error("camera: the camera matrix must hold finite numbers");
  // A lens that sees one pixel as more than about 1° (fx < 50 px), or its
  // whole image as less than 0.06° (fx over 1000 image widths), is no
  // camera a measurement can be made with: such values are typing errors.
  const double largest = std::max(width, height);
  if (!(k_(0, 0) > 0.0) || !(k_(1, 1) > 0.0)) {
    throw Error("camera: focal lengths fx, fy must be positive");
  }
  if (k_(0, 0) < 50.0 || k_(1, 1) < 50.0 || k_(0, 0) > 1000.0 * largest || k_(1, 1) > 1000.0 * largest) {
    throw Error("camera: focal lengths fx, fy must be 50…" + std::to_string(static_cast<long long>(1000.0 * largest)) +
                " px for this image size");
  }
  if (std::abs(k_(0, 2) - 0.5 * width) > width || std::abs(k_(1, 2) - 0.5 * height) > height) {
    throw Error("camera: the principal point (cx, cy) must lie within an image size of the image centre");
  }
  for (double c : distortion_) {
    if (!std::isfinite(c) || std::abs(c) > 1000.0) throw Error("camera: distortion coefficients must be finite and within ±1000");
  }
  if (!AllowedCoefficientCount(distortion_.size())) {
    throw Error("camera: distortion must have 0, 4, 5, 8 or 12 coefficients (OpenCV order), got " +
                std::to_string(distortion_.size()));
  }
  k_inverse_ = k_.inverse();
  // The lens model must be invertible out to the image's border: a pixel no
  // ray reaches (the model folds back before it) means coefficients that
  // describe no lens, often a calibration that ran away.
  for (int u : {0, width / 2, width - 1}) {
    for (int v : {0, height / 2, height - 1}) {
      if (!Undistort(Eigen::Vector2d(u, v))) {
        throw Error("camera: the distortion coefficients fold the image back on itself before pixel (" + std::to_string(u) + ", " +
                    std::to_string(v) + "): no ray reaches it; recalibrate, or give coefficients of a real lens");
      }
    }
  }
}

bool PinholeCamera::has_distortion() const {
  for (double c : distortion_) {
    if (c != 0.0) return true;
  }
  return false;
}

bool PinholeCamera::Contains(const Eigen::Vector2d& pixel) const {
  return pixel.x() >= -0.5 && pixel.y() >= -0.5 && pixel.x() <= width_ - 0.5 && pixel.y() <= height_ - 0.5;
}

Eigen::Vector2d PinholeCamera::Distort(const Eigen::Vector2d& xy, Eigen::Matrix2d* jacobian) const {
  const double x = xy.x(), y = xy.y();
  const double k1 = coefficient(0), k2 = coefficient(1), p1 = coefficient(2), p2 = coefficient(3);
  const double k3 = coefficient(4), k4 = coefficient(5), k5 = coefficient(6), k6 = coefficient(7);
  const double s1 = coefficient(8), s2 = coefficient(9), s3 = coefficient(10), s4 = coefficient(11);
  const double r2 = x * x + y * y, r4 = r2 * r2, r6 = r4 * r2;
  const double a = 1.0 + k1 * r2 + k2 * r4 + k3 * r6;
  const double b = 1.0 + k4 * r2 + k5 * r4 + k6 * r6;
  const double radial = a / b;
  Eigen::Vector2d out;
  out.x() = x * radial + 2.0 * p1 * x * y + p2 * (r2 + 2.0 * x * x) + s1 * r2 + s2 * r4;
  out.y() = y * radial + p1 * (r2 + 2.0 * y * y) + 2.0 * p2 * x * y + s3 * r2 + s4 * r4;
  if (jacobian) {
    const double da = k1 + 2.0 * k2 * r2 + 3.0 * k3 * r4;
    const double db = k4 + 2.0 * k5 * r2 + 3.0 * k6 * r4;
    const double radial_r2 = (da * b - a * db) / (b * b);  // d(radial)/d(r²)
    (*jacobian)(0, 0) = radial + 2.0 * x * x * radial_r2 + 2.0 * p1 * y + 6.0 * p2 * x + 2.0 * s1 * x + 4.0 * s2 * r2 * x;
    (*jacobian)(0, 1) = 2.0 * x * y * radial_r2 + 2.0 * p1 * x + 2.0 * p2 * y + 2.0 * s1 * y + 4.0 * s2 * r2 * y;
    (*jacobian)(1, 0) = 2.0 * x * y * radial_r2 + 2.0 * p1 * x + 2.0 * p2 * y + 2.0 * s3 * x + 4.0 * s4 * r2 * x;
    (*jacobian)(1, 1) = radial + 2.0 * y * y * radial_r2 + 6.0 * p1 * y + 2.0 * p2 * x + 2.0 * s3 * y + 4.0 * s4 * r2 * y;
  }
  return out;
}

Eigen::Vector2d PinholeCamera::NormalisedToPixel(const Eigen::Vector2d& d) const {
  return {k_(0, 0) * d.x() + k_(0, 1) * d.y() + k_(0, 2), k_(1, 1) * d.y() + k_(1, 2)};
}

Eigen::Vector2d PinholeCamera::PixelToNormalised(const Eigen::Vector2d& pixel) const {
  const Eigen::Vector3d m = k_inverse_ * Eigen::Vector3d(pixel.x(), pixel.y(), 1.0);
  return m.head<2>() / m.z();
}

Eigen::Vector2d PinholeCamera::Project(const Eigen::Vector3d& p) const {
  if (!(p.z() > 0.0)) return {kNaN, kNaN};
  const Eigen::Vector2d normalised(p.x() / p.z(), p.y() / p.z());
  return NormalisedToPixel(distortion_.empty() ? normalised : Distort(normalised));
}

std::optional<Eigen::Vector2d> PinholeCamera::Undistort(const Eigen::Vector2d& pixel) const {
  const Eigen::Vector2d target = PixelToNormalised(pixel);
  if (!target.allFinite()) return std::nullopt;
  if (!has_distortion()) return target;
  // Newton's method on Distort(x) = target, started at the distorted point.
  // Converges to machine precision in a few steps wherever the model is
  // invertible; a tolerance of 1e-15 in normalised units is far below 1e-6 px.
  // A root is the pixel's ray only on the lens's own branch: where the
  // model is orientation-preserving (det J > 0, not past a fold) and on the
  // pixel's side of the axis (a folding model also maps points through it).
  const auto on_the_lens_branch = [&](const Eigen::Vector2d& x, const Eigen::Matrix2d& jacobian) -> std::optional<Eigen::Vector2d> {
    if (!(jacobian.determinant() > 0.0) || x.dot(target) < 0.0) return std::nullopt;
    return x;
  };
  Eigen::Vector2d x = target;
  Eigen::Matrix2d jacobian;
  for (int iteration = 0; iteration < 100; ++iteration) {
    const Eigen::Vector2d residual = Distort(x, &jacobian) - target;
    if (residual.norm() < 1e-15) return on_the_lens_branch(x, jacobian);
    const double det = jacobian.determinant();
    if (!std::isfinite(det) || std::abs(det) < 1e-12) return std::nullopt;
    Eigen::Vector2d step = jacobian.inverse() * residual;
    // Damp steps that would leave the neighbourhood where the model is sane.
    const double limit = 0.5 * (1.0 + x.norm());
    if (step.norm() > limit) step *= limit / step.norm();
    x -= step;
    if (!x.allFinite()) return std::nullopt;
  }
  const Eigen::Vector2d residual = Distort(x, &jacobian) - target;
  if (residual.norm() < 1e-12) return on_the_lens_branch(x, jacobian);
  return std::nullopt;
}

std::optional<Eigen::Vector3d> PinholeCamera::PixelToRay(const Eigen::Vector2d& pixel) const {
  const auto normalised = Undistort(pixel);
  if (!normalised) return std::nullopt;
  return Eigen::Vector3d(normalised->x(), normalised->y(), 1.0);
}

std::optional<Eigen::Vector2d> PinholeCamera::UndistortPixel(const Eigen::Vector2d& pixel) const {
  const auto normalised = Undistort(pixel);
  if (!normalised) return std::nullopt;
  return NormalisedToPixel(*normalised);
}

std::vector<Eigen::Vector2d> PinholeCamera::Project(const std::vector<Eigen::Vector3d>& points) const {
  std::vector<Eigen::Vector2d> pixels;
  pixels.reserve(points.size());
  for (const auto& p : points) pixels.push_back(Project(p));
  return pixels;
}

std::vector<Eigen::Vector3d> PinholeCamera::PixelToRay(const std::vector<Eigen::Vector2d>& pixels) const {
  std::vector<Eigen::Vector3d> rays;
  rays.reserve(pixels.size());
  for (const auto& pixel : pixels) rays.push_back(PixelToRay(pixel).value_or(Eigen::Vector3d::Constant(kNaN)));
  return rays;
}

cv::Mat PinholeCamera::Project(const cv::Mat& points) const {
  const int n = BatchRows<3>(points, "camera: points to project");
  cv::Mat pixels(n, 2, CV_64F);
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector2d pixel = Project(RowOf<3>(points, i));
    pixels.at<double>(i, 0) = pixel.x();
    pixels.at<double>(i, 1) = pixel.y();
  }
  return pixels;
}

cv::Mat PinholeCamera::PixelToRay(const cv::Mat& pixels) const {
  const int n = BatchRows<2>(pixels, "camera: pixels to unproject");
  cv::Mat rays(n, 3, CV_64F);
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d ray = PixelToRay(Eigen::Vector2d(RowOf<2>(pixels, i))).value_or(Eigen::Vector3d::Constant(kNaN));
    for (int c = 0; c < 3; ++c) rays.at<double>(i, c) = ray[c];
  }
  return rays;
}

cv::Mat PinholeCamera::CameraMatrixMat() const {
  cv::Mat k(3, 3, CV_64F);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) k.at<double>(r, c) = k_(r, c);
  return k;
}

cv::Mat PinholeCamera::DistortionMat() const {
  cv::Mat d(1, static_cast<int>(distortion_.size()), CV_64F);
  for (size_t i = 0; i < distortion_.size(); ++i) d.at<double>(0, static_cast<int>(i)) = distortion_[i];
  return d;
}

}  // namespace monosl
