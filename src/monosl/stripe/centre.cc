#include "monosl/stripe/centre.h"

#include <algorithm>
#include <cmath>

#include "monosl/core/statistics.h"

namespace monosl::stripe {
namespace {

template <typename T>
inline double Pixel(const cv::Mat& m, int x, int y) {
  x = std::clamp(x, 0, m.cols - 1);
  y = std::clamp(y, 0, m.rows - 1);
  return m.ptr<T>(y)[x];
}

// Below this σ the sampled Gaussian-derivative kernels are too coarse and
// Steger's centre takes a bias that depends on the sub-pixel phase.
constexpr double kMinSmoothingSigma = 1.3;

double Phi(double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); }
double Gauss(double x, double s) { return std::exp(-0.5 * x * x / (s * s)) / (std::sqrt(2.0 * M_PI) * s); }
double GaussDerivative(double x, double s) { return -x / (s * s) * Gauss(x, s); }

// The local background beside the stripe: the mean of two pixels on each side
// just beyond `half` rows from the centre.
template <typename T>
double LocalBackground(const cv::Mat& m, int x, int y, int half) {
  return 0.25 * (Pixel<T>(m, x, y - half - 1) + Pixel<T>(m, x, y - half - 2) + Pixel<T>(m, x, y + half + 1) +
                 Pixel<T>(m, x, y + half + 2));
}

constexpr double kFlankFloor = 0.05;  // flank pixels below this share of the clip level over the background are left out

}  // namespace

CentreEstimator::CentreEstimator(Estimator kind, double sigma_px, int max_value)
    : kind_(kind), sigma_(std::clamp(sigma_px, kMinSmoothingSigma, 20.0)), max_value_(max_value) {
  window_ = std::max(2, static_cast<int>(std::ceil(2.5 * sigma_)));
  radius_ = static_cast<int>(std::ceil(3.0 * sigma_)) + 1;
  // Steger's kernels integrated over each pixel (Steger 1998, eq. 20 ff.).
  for (int k = -radius_; k <= radius_; ++k) {
    g0_.push_back(static_cast<float>(Phi((k + 0.5) / sigma_) - Phi((k - 0.5) / sigma_)));
    g1_.push_back(static_cast<float>(Gauss(k - 0.5, sigma_) - Gauss(k + 0.5, sigma_)));
    g2_.push_back(static_cast<float>(GaussDerivative(k + 0.5, sigma_) - GaussDerivative(k - 0.5, sigma_)));
  }
}

Centre CentreEstimator::Estimate(const cv::Mat& signal, int x, int y0, int y1, VerticalSumCache* cache) const {
  return signal.depth() == CV_8U ? EstimateT<uint8_t>(signal, x, y0, y1, cache)
                                 : EstimateT<uint16_t>(signal, x, y0, y1, cache);
}

template <typename T>
Centre CentreEstimator::EstimateT(const cv::Mat& signal, int x, int y0, int y1, VerticalSumCache* cache) const {
  // The profile's maximum after a [1 2 1] smoothing across it: robust to single noisy pixels.
  int peak = y0;
  double best = -1.0;
  for (int y = std::max(0, y0 - 1); y <= std::min(signal.rows - 1, y1 + 1); ++y) {
    const double s = Pixel<T>(signal, x, y - 1) + 2.0 * Pixel<T>(signal, x, y) + Pixel<T>(signal, x, y + 1);
    if (s > best) {
      best = s;
      peak = y;
    }
  }
  if (Pixel<T>(signal, x, peak) >= max_value_) return ClippedCentre<T>(signal, x, peak);
  const double background = LocalBackground<T>(signal, x, peak, window_);
  Centre c;
  switch (kind_) {
    case Estimator::kCentreOfMass:
      c = CentreOfMass<T>(signal, x, peak, background);
      break;
    case Estimator::kGaussian3:
      c = Gaussian3<T>(signal, x, peak, background);
      break;
    case Estimator::kSteger:
      c = Steger<T>(signal, x, peak, background, cache);
      break;
  }
  if (!c.ok) return c;
  const double top = Pixel<T>(signal, x, peak);
  c.intensity = static_cast<float>(top - background);
  c.saturated = top >= max_value_;
  return c;
}

// A clipped core's values are unknown, not bright: the centre is where a
// Gaussian through the unclipped flanks either side peaks (least squares on
// ln(v − background), each pixel weighted by (v − background)², Caruana's
// weighting), or the clipped run's middle when the flanks leave too little
// to fit. The local background is taken beyond the flanks.
template <typename T>
Centre CentreEstimator::ClippedCentre(const cv::Mat& signal, int x, int peak) const {
  int first = peak, last = peak;
  while (first > 0 && Pixel<T>(signal, x, first - 1) >= max_value_) --first;
  while (last + 1 < signal.rows && Pixel<T>(signal, x, last + 1) >= max_value_) ++last;
  const int reach = static_cast<int>(std::ceil(3.0 * sigma_));
  const double background = 0.25 * (Pixel<T>(signal, x, first - reach - 1) + Pixel<T>(signal, x, first - reach - 2) +
                                     Pixel<T>(signal, x, last + reach + 1) + Pixel<T>(signal, x, last + reach + 2));
  const double middle = 0.5 * (first + last);
  const double floor = kFlankFloor * (max_value_ - background);
  // Normal equations of ln(v − b) = a0 + a1 t + a2 t², t = y − middle.
  double m[3][3] = {}, r[3] = {};
  int sides = 0;
  for (const int side : {-1, 1}) {
    bool any = false;
    for (int k = 1; k <= reach; ++k) {
      const int y = side < 0 ? first - k : last + k;
      if (y < 0 || y >= signal.rows) break;
      const double v = Pixel<T>(signal, x, y) - background;
      if (v < floor) break;
      const double t = y - middle, w = v * v, l = std::log(v);
      const double powers[3] = {1.0, t, t * t};
      for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) m[i][j] += w * powers[i] * powers[j];
        r[i] += w * powers[i] * l;
      }
      any = true;
    }
    sides += any;
  }
  Centre c;
  c.ok = true;
  c.x = x;
  c.y = middle;
  c.width = static_cast<float>(std::max(sigma_, 0.5 * (last - first + 1)));
  c.intensity = static_cast<float>(max_value_ - background);
  c.saturated = true;
  if (sides < 2) return c;
  // Cramer's rule on the 3×3 system.
  auto det3 = [](const double a[3][3]) {
    return a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1]) - a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0]) +
           a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0]);
  };
  const double d = det3(m);
  if (std::abs(d) < 1e-12) return c;
  double m1[3][3], m2[3][3];
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) m1[i][j] = m2[i][j] = m[i][j];
    m1[i][1] = r[i];
    m2[i][2] = r[i];
  }
  const double a1 = det3(m1) / d, a2 = det3(m2) / d;
  if (!(a2 < 0)) return c;
  const double offset = -a1 / (2.0 * a2);
  if (std::abs(offset) > 0.5 * (last - first) + 1.0) return c;  // the fit strays beyond the clipped run
  c.y = middle + offset;
  c.width = static_cast<float>(std::sqrt(-0.5 / a2));
  return c;
}

template <typename T>
Centre CentreEstimator::CentreOfMass(const cv::Mat& signal, int x, int y, double background) const {
  double sum = 0, moment = 0, second = 0;
  for (int k = -window_; k <= window_; ++k) {
    const double v = std::max(0.0, Pixel<T>(signal, x, y + k) - background);
    sum += v;
    moment += v * k;
    second += v * k * k;
  }
  Centre c;
  if (sum <= 0) return c;
  const double mean = moment / sum;
  c.ok = true;
  c.x = x;
  c.y = y + mean;
  c.width = static_cast<float>(std::sqrt(std::max(0.0, second / sum - mean * mean)));
  return c;
}

template <typename T>
Centre CentreEstimator::Gaussian3(const cv::Mat& signal, int x, int y, double background) const {
  const double a = std::max(0.5, Pixel<T>(signal, x, y - 1) - background);
  const double b = std::max(0.5, Pixel<T>(signal, x, y) - background);
  const double c3 = std::max(0.5, Pixel<T>(signal, x, y + 1) - background);
  const double la = std::log(a), lb = std::log(b), lc = std::log(c3);
  const double denominator = la - 2.0 * lb + lc;
  if (!(denominator < -1e-9)) return CentreOfMass<T>(signal, x, y, background);  // flat (saturated) top
  const double delta = 0.5 * (la - lc) / denominator;
  if (std::abs(delta) > 1.0) return CentreOfMass<T>(signal, x, y, background);
  Centre c;
  c.ok = true;
  c.x = x;
  c.y = y + delta;
  c.width = static_cast<float>(std::sqrt(-1.0 / denominator));
  return c;
}

template <typename T>
void CentreEstimator::VerticalSums(const cv::Mat& signal, int column, int y, float* s0, float* s1, float* s2) const {
  const int r = radius_, n = 2 * r + 1;
  float a = 0, b = 0, c = 0;
  if (column >= 0 && column < signal.cols && y - r >= 0 && y + r < signal.rows) {
    const size_t stride = signal.step1();
    const T* p = signal.ptr<T>(y - r) + column;
    for (int j = 0; j < n; ++j, p += stride) {
      const float value = static_cast<float>(*p);
      a += g0_[j] * value;
      b += g1_[j] * value;
      c += g2_[j] * value;
    }
  } else {
    for (int j = 0; j < n; ++j) {
      const float value = static_cast<float>(Pixel<T>(signal, column, y - r + j));
      a += g0_[j] * value;
      b += g1_[j] * value;
      c += g2_[j] * value;
    }
  }
  *s0 = a;
  *s1 = b;
  *s2 = c;
}

template <typename T>
CentreEstimator::Responses CentreEstimator::ResponsesAt(const cv::Mat& signal, int x, int y, VerticalSumCache* cache,
                                                        bool full) const {
  const int r = radius_;
  const int n = 2 * r + 1;
  Responses out;
  for (int i = 0; i < n; ++i) {
    const int column = x - r + i;
    float s0, s1, s2;
    if (cache) {
      VerticalSumCache::Entry& e = cache->Slot(column, y);
      if (e.x != column || e.y != y) {
        VerticalSums<T>(signal, column, y, &e.s0, &e.s1, &e.s2);
        e.x = column;
        e.y = y;
      }
      s0 = e.s0;
      s1 = e.s1;
      s2 = e.s2;
    } else {
      VerticalSums<T>(signal, column, y, &s0, &s1, &s2);
    }
    out.r += g0_[i] * s0;
    out.ry += g0_[i] * s1;
    out.ryy += g0_[i] * s2;
    if (full) {
      out.rx += g1_[i] * s0;
      out.rxx += g2_[i] * s0;
      out.rxy += g1_[i] * s1;
    }
  }
  return out;
}

// Steger's line point (Steger 1998): Gaussian-derivative responses, the
// Hessian's most negative eigenvalue marks a bright line and gives its
// normal. Steger then takes one Newton step t = −∇r·n / nᵀHn from the
// nearest pixel; for a Gaussian profile that step is short by δ³/σc² (up to
// 0.04 px half a pixel off). Here the centre in the column is instead the
// zero of ∂r/∂y between the two pixels that bracket it, by cubic Hermite
// interpolation of ∂r/∂y and ∂²r/∂y² — exact to O(h⁴) and on the column.
template <typename T>
Centre CentreEstimator::Steger(const cv::Mat& signal, int x, int y, double background, VerticalSumCache* cache) const {
  Responses a = ResponsesAt<T>(signal, x, y, cache, true);
  const double half_trace = 0.5 * (a.rxx + a.ryy);
  const double root = std::sqrt(0.25 * (a.rxx - a.ryy) * (a.rxx - a.ryy) + a.rxy * a.rxy);
  const double lambda = half_trace - root;
  if (!(lambda < 0) || !(a.ryy < 0)) return {};
  // Bracket the zero of ∂r/∂y: [y_a, y_a + 1] with ∂r/∂y ≥ 0 at y_a and ≤ 0 at y_a + 1.
  int ya = a.ry >= 0 ? y : y - 1;
  Responses lower = a.ry >= 0 ? a : ResponsesAt<T>(signal, x, ya, cache, false);
  Responses upper = a.ry >= 0 ? ResponsesAt<T>(signal, x, ya + 1, cache, false) : a;
  for (int step = 0; step < 3 && !(lower.ry >= 0 && upper.ry <= 0); ++step) {
    if (lower.ry < 0) {
      --ya;
      upper = lower;
      lower = ResponsesAt<T>(signal, x, ya, cache, false);
    } else {
      ++ya;
      lower = upper;
      upper = ResponsesAt<T>(signal, x, ya + 1, cache, false);
    }
  }
  if (!(lower.ry >= 0 && upper.ry <= 0)) return {};
  // Hermite cubic of f = ∂r/∂y on [0, 1]; Newton from the linear guess.
  const double f0 = lower.ry, f1 = upper.ry, m0 = lower.ryy, m1 = upper.ryy;
  auto f = [&](double t, double* derivative) {
    const double t2 = t * t, t3 = t2 * t;
    *derivative = (6 * t2 - 6 * t) * f0 + (3 * t2 - 4 * t + 1) * m0 + (-6 * t2 + 6 * t) * f1 + (3 * t2 - 2 * t) * m1;
    return (2 * t3 - 3 * t2 + 1) * f0 + (t3 - 2 * t2 + t) * m0 + (-2 * t3 + 3 * t2) * f1 + (t3 - t2) * m1;
  };
  double t = f0 - f1 > 0 ? f0 / (f0 - f1) : 0.5;
  for (int iteration = 0; iteration < 4; ++iteration) {
    double derivative;
    const double value = f(t, &derivative);
    if (!(derivative < 0)) break;
    t = std::clamp(t - value / derivative, 0.0, 1.0);
  }
  Centre c;
  c.ok = true;
  c.x = x;
  c.y = ya + t;
  // For a Gaussian profile of σp smoothed by σs: σc² = σp² + σs² = −r/r_yy at the peak.
  const Responses& nearest = t < 0.5 ? lower : upper;
  const double sigma_c2 = nearest.ryy < 0 ? -(nearest.r - background) / nearest.ryy : 0.0;
  c.width = static_cast<float>(std::sqrt(std::max(0.09, sigma_c2 - sigma_ * sigma_)));
  return c;
}

double MeasureStripeSigma(const cv::Mat& signal, const std::vector<int>& xs, const std::vector<int>& ys) {
  std::vector<double> widths;
  for (size_t k = 0; k < xs.size(); ++k) {
    const int x = xs[k], y = ys[k];
    double values[17];
    double low = 1e300;
    for (int j = -8; j <= 8; ++j) {
      values[j + 8] = signal.depth() == CV_8U ? Pixel<uint8_t>(signal, x, y + j) : Pixel<uint16_t>(signal, x, y + j);
      low = std::min(low, values[j + 8]);
    }
    double sum = 0, moment = 0, second = 0;
    for (int j = -8; j <= 8; ++j) {
      const double v = values[j + 8] - low;
      sum += v;
      moment += v * j;
      second += v * j * j;
    }
    if (sum <= 0) continue;
    const double mean = moment / sum;
    const double variance = second / sum - mean * mean;
    if (variance > 0) widths.push_back(std::sqrt(variance));
  }
  if (widths.empty()) return 1.5;
  // The window's floor makes the second moment a little high for wide windows; it is a starting value.
  return Median(std::move(widths));
}

}  // namespace monosl::stripe
