#include "monosl/stripe/piece_ends.h"

#include <algorithm>
#include <cmath>
#include <optional>

#include "monosl/core/statistics.h"

namespace monosl::stripe {
namespace {

constexpr int kFitPoints = 12;     // points of the piece's course fitted near an end
constexpr int kPlateauFrom = 3;    // the plateau is taken this many columns inside …
constexpr int kPlateauTo = 18;     // … to this many
constexpr int kSearchOutside = 8;  // columns searched beyond the last point
constexpr int kRunOnColumns = 9;    // the light past an end is taken as the median over this many columns …
constexpr int kMaxRunOnPx = 256;   // … followed at most this far, a window every kRunOnStep columns
constexpr int kRunOnStep = 3;
// A corner: at most kMaxWallPoints centres at the end fall away from the course fitted over the
// kCourseFitPoints before them, the first by kOnsetSigma σ, the last by kDepartPx and kDepartSigma σ,
// turning off by kMinBend in slope at least, with the light on the course gone within kLightGone columns.
constexpr int kMaxWallPoints = 16, kCourseFitPoints = 24, kLightGone = 4;
constexpr double kOnsetSigma = 3.0, kDepartPx = 0.5, kDepartSigma = 8.0, kMinBend = 0.15;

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

// The same on one side of the stripe only, from its centre row away from
// `side` (+1: rows below the centre are left out, −1: rows above): light that
// leaves the course towards that side (a lit wall beyond a corner) is not counted.
template <typename T>
double SideAmplitude(const cv::Mat& m, int x, double y, int half, int side) {
  const int centre = static_cast<int>(std::lround(y));
  double sum = 0;
  for (int k = 0; k <= half; ++k) sum += Value<T>(m, x, centre - side * k);
  const double background = 0.5 * (Value<T>(m, x, centre - side * (half + 1)) + Value<T>(m, x, centre - side * (half + 2)));
  return sum - (half + 1) * background;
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

// The corner where the piece's last centres (towards `direction`) bend off
// its course, or nothing; `wall` gets how many centres lie beyond it.
template <typename T>
std::optional<Eigen::Vector2d> Corner(const cv::Mat& m, double sigma, const std::vector<Centre>& points, int direction, size_t* wall) {
  const size_t n = points.size();
  if (n < static_cast<size_t>(kMaxWallPoints + kCourseFitPoints)) return std::nullopt;
  // Centres ordered towards the end, as (x, y).
  std::vector<Eigen::Vector2d> p(n);
  for (size_t i = 0; i < n; ++i) {
    const Centre& c = points[direction > 0 ? i : n - 1 - i];
    p[i] = Eigen::Vector2d(c.x, c.y);
  }
  const size_t course_end = n - kMaxWallPoints, course_begin = course_end - kCourseFitPoints;
  std::vector<Centre> course_points;
  for (size_t i = course_begin; i < course_end; ++i) course_points.push_back({true, p[i].x(), p[i].y()});
  double a, b;
  FitLine(course_points, 0, course_points.size(), &a, &b);
  double sum2 = 0;
  for (const Centre& c : course_points) sum2 += std::pow(c.y - (a + b * c.x), 2);
  const double sigma_course = std::max(0.02, std::sqrt(sum2 / course_points.size()));
  std::vector<double> off(n);
  for (size_t i = 0; i < n; ++i) off[i] = p[i].y() - (a + b * p[i].x());
  const double sign = off[n - 1] >= 0 ? 1.0 : -1.0;
  size_t onset = n - 1;
  while (onset > course_end && sign * off[onset - 1] > kOnsetSigma * sigma_course && sign * off[onset - 1] < sign * off[onset]) --onset;
  if (n - onset < 2 || onset <= course_end || std::abs(off[onset - 1]) > kOnsetSigma * sigma_course ||
      sign * off[onset] < kOnsetSigma * sigma_course || sign * off[n - 1] < std::max(kDepartPx, kDepartSigma * sigma_course)) {
    return std::nullopt;
  }
  std::vector<Centre> wall_points;
  for (size_t i = onset; i < n; ++i) wall_points.push_back({true, p[i].x(), p[i].y()});
  double wa, wb;
  FitLine(wall_points, 0, wall_points.size(), &wa, &wb);
  if (std::abs(wb - b) < kMinBend) return std::nullopt;
  const int half = std::max(1, static_cast<int>(std::ceil(1.2 * sigma)));
  std::vector<double> plateau;
  for (size_t i = course_begin; i < course_end; ++i) {
    plateau.push_back(Amplitude<T>(m, static_cast<int>(std::lround(p[i].x())), a + b * p[i].x(), half));
  }
  const double level = 0.5 * Median(std::move(plateau));
  // The corner is where the light on the surface's course falls to half its
  // level, on the side of the stripe away from the wall (smoothed along the
  // course against speckle). The centres between the onset and the corner
  // are pulled towards the wall by the blur: lines fitted through them meet
  // a few pixels inside the panel, which is only the fallback.
  const int wall_side = sign > 0 ? 1 : -1;
  std::vector<double> side_plateau;
  for (size_t i = course_begin; i < course_end; ++i) {
    side_plateau.push_back(SideAmplitude<T>(m, static_cast<int>(std::lround(p[i].x())), a + b * p[i].x(), half, wall_side));
  }
  const double side_level = 0.5 * Median(std::move(side_plateau));
  auto light = [&](int x) {
    return 0.25 * (SideAmplitude<T>(m, x - 1, a + b * (x - 1), half, wall_side) + 2.0 * SideAmplitude<T>(m, x, a + b * x, half, wall_side) +
                   SideAmplitude<T>(m, x + 1, a + b * (x + 1), half, wall_side));
  };
  double x = std::abs(wb - b) > 1e-9 ? (a - wa) / (wb - b) : p[onset].x();
  x = std::clamp(x, std::min(p[onset - 1].x(), p[onset].x()), std::max(p[onset - 1].x(), p[onset].x()));
  const int from = static_cast<int>(std::lround(p[onset - 1].x())) - 2 * direction;
  const int to = static_cast<int>(std::lround(p[n - 1].x())) + kSearchOutside * direction;
  if (from >= 1 && from < m.cols - 1 && side_level > 0 && light(from) >= side_level) {
    double previous = light(from);
    for (int column = from + direction; direction * (to - column) >= 0 && column >= 1 && column < m.cols - 1; column += direction) {
      const double value = light(column);
      if (value < side_level) {
        x = column - direction + direction * (previous - side_level) / (previous - value);
        break;
      }
      previous = value;
    }
  }
  // The light on the surface's course must end at the corner; a wandering centre (speckle) leaves it on.
  const int beyond = static_cast<int>(std::lround(x)) + direction * kLightGone;
  if (beyond < 0 || beyond >= m.cols || !(Amplitude<T>(m, beyond, a + b * beyond, half) < level)) return std::nullopt;
  *wall = n - onset;
  return Eigen::Vector2d(x, a + b * x);
}

// One end; `direction` is +1 for the end at increasing x, −1 for the other.
// `runs_on_px` gets how far the light goes on past it (LocateEnds).
template <typename T>
Eigen::Vector2d End(const cv::Mat& m, double sigma, std::vector<Centre>* track, int direction, float* runs_on_px) {
  *runs_on_px = 0;
  size_t wall = 0;
  if (const auto corner = Corner<T>(m, sigma, *track, direction, &wall)) {
    if (direction > 0) {
      track->erase(track->end() - wall, track->end());
    } else {
      track->erase(track->begin(), track->begin() + wall);
    }
    return *corner;
  }
  const std::vector<Centre>& points = *track;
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
  // A piece shorter than the plateau cannot show its own level: where its light ends is not known.
  if (std::abs(points.back().x - points.front().x) < kPlateauTo) *runs_on_px = kMaxRunOnPx;
  if (plateau.size() < 3) return fallback;
  const double level = 0.5 * Median(std::move(plateau));
  if (!(level > 0)) return fallback;

  // How far the light runs on past the last centre along the course: to the
  // middle of the last window of kRunOnColumns columns whose median (against
  // speckle) stands at half the plateau or more, followed to the image border.
  if (*runs_on_px == 0) {
    std::vector<double> light;  // per column past the last centre
    for (int k = 1; k <= kMaxRunOnPx; k += kRunOnStep) {
      while (static_cast<int>(light.size()) < k - 1 + kRunOnColumns) {
        const int x = last_column + direction * (static_cast<int>(light.size()) + 1);
        if (x < 0 || x >= m.cols) break;
        light.push_back(Amplitude<T>(m, x, a + b * x, half));
      }
      if (static_cast<int>(light.size()) < k - 1 + kRunOnColumns) break;
      if (Median(std::vector<double>(light.begin() + (k - 1), light.begin() + (k - 1 + kRunOnColumns))) < level) break;
      *runs_on_px = static_cast<float>(k + kRunOnColumns / 2);
    }
  }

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

void LocateEnds(const cv::Mat& signal, double sigma, std::vector<Centre>* points, Eigen::Vector2d ends[2], float runs_on_px[2]) {
  if (points->empty()) return;
  float open[2];
  if (signal.depth() == CV_8U) {
    ends[0] = End<uint8_t>(signal, sigma, points, -1, &open[0]);
    ends[1] = End<uint8_t>(signal, sigma, points, +1, &open[1]);
  } else {
    ends[0] = End<uint16_t>(signal, sigma, points, -1, &open[0]);
    ends[1] = End<uint16_t>(signal, sigma, points, +1, &open[1]);
  }
  if (runs_on_px) std::copy(open, open + 2, runs_on_px);
}

}  // namespace monosl::stripe
