#include "monosl/stripe/piece_ends.h"

#include <algorithm>
#include <cmath>

#include "monosl/core/statistics.h"

namespace monosl::stripe {
namespace {

constexpr int kFitPoints = 12;     // points of the piece's course fitted near an end
constexpr int kPlateauFrom = 3;    // the plateau is taken this many columns inside …
constexpr int kPlateauTo = 18;     // … to this many
constexpr int kSearchOutside = 8;  // columns searched beyond the last point

template <typename T>
double Value(const cv::Mat& m, int x, int y) {
  return m.ptr<T>(std::clamp(y, 0, m.rows - 1))[std::clamp(x, 0, m.cols - 1)];
}

// Light of the stripe in column x around row y: the sum across it, less the local background.
template <typename T>
double Amplitude(const cv::Mat& m, int x, double y, int half) {
  const int centre = static_cast<int>(std::lround(y));
  double sum = 0;
  for (int k = -half; k <= half; ++k) sum += Value<T>(m, x, centre + k);
  const double background = 0.25 * (Value<T>(m, x, centre - half - 1) + Value<T>(m, x, centre - half - 2) +
                                    Value<T>(m, x, centre + half + 1) + Value<T>(m, x, centre + half + 2));
  return sum - (2 * half + 1) * background;
}

// y = a + b·x through the given points.
void FitLine(const std::vector<Centre>& p, size_t first, size_t count, double* a, double* b) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (size_t i = first; i < first + count; ++i) {
    sx += p[i].x;
    sy += p[i].y;
    sxx += p[i].x * p[i].x;
    sxy += p[i].x * p[i].y;
  }
  const double n = static_cast<double>(count);
  const double d = n * sxx - sx * sx;
  *b = std::abs(d) > 1e-12 ? (n * sxy - sx * sy) / d : 0.0;
  *a = (sy - *b * sx) / n;
}

// One end; `direction` is +1 for the end at increasing x, −1 for the other.
template <typename T>
Eigen::Vector2d End(const cv::Mat& m, double sigma, const std::vector<Centre>& points, int direction) {
  const size_t n = points.size();
  // The course near the end, leaving out the last few centres, which the
  // end of the light itself can pull (a 2D filter straddles the end).
  const size_t skip = std::min<size_t>(n / 3, static_cast<size_t>(std::ceil(2.0 * sigma)));
  const size_t count = std::min<size_t>(n - skip, kFitPoints);
  double a, b;
  FitLine(points, direction > 0 ? n - skip - count : skip, count, &a, &b);
  const Centre& last = direction > 0 ? points.back() : points.front();
  const int last_column = static_cast<int>(std::lround(last.x));
  const int half = std::max(2, static_cast<int>(std::ceil(2.5 * sigma)));

  std::vector<double> plateau;
  for (int k = kPlateauFrom; k <= kPlateauTo; ++k) {
    const int x = last_column - direction * k;
    if (x < 0 || x >= m.cols) break;
    plateau.push_back(Amplitude<T>(m, x, a + b * x, half));
  }
  const Eigen::Vector2d fallback(last.x, last.y);
  if (plateau.size() < 3) return fallback;
  const double level = 0.5 * Median(std::move(plateau));
  if (!(level > 0)) return fallback;

  int previous_x = last_column - direction * kPlateauFrom;
  double previous = Amplitude<T>(m, previous_x, a + b * previous_x, half);
  for (int k = -kPlateauFrom + 1; k <= kSearchOutside; ++k) {
    const int x = last_column + direction * k;
    if (x < 0 || x >= m.cols) {
      // The stripe runs out of the image: its end is the image border.
      const double border = direction > 0 ? m.cols - 0.5 : -0.5;
      return {border, a + b * border};
    }
    const double value = Amplitude<T>(m, x, a + b * x, half);
    if (previous >= level && value < level) {
      const double end_x = previous_x + direction * (previous - level) / (previous - value);
      return {end_x, a + b * end_x};
    }
    previous = value;
    previous_x = x;
  }
  return fallback;
}

}  // namespace

void LocateEnds(const cv::Mat& signal, double sigma, const std::vector<Centre>& points, Eigen::Vector2d ends[2]) {
  if (points.empty()) return;
  if (signal.depth() == CV_8U) {
    ends[0] = End<uint8_t>(signal, sigma, points, -1);
    ends[1] = End<uint8_t>(signal, sigma, points, +1);
  } else {
    ends[0] = End<uint16_t>(signal, sigma, points, -1);
    ends[1] = End<uint16_t>(signal, sigma, points, +1);
  }
}

}  // namespace monosl::stripe
