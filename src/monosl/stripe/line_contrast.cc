#include "monosl/stripe/line_contrast.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "monosl/stripe/signal_rows.h"

namespace monosl::stripe {
namespace {

constexpr int kMinReach = 4, kMaxReach = 12;
constexpr double kReachSigmas = 3.0;     // the profile is below 1.2 % of its height this far out
constexpr int kSampleColumns = 96;       // columns sampled for the first σ guess …
constexpr double kThinQuantile = 0.25;   // … and the share of them, the thinnest first, that is taken
constexpr int kWidthWindow = 10;         // rows either side of a column's brightest pixel in the guess

// b − max(a, c) where b is larger, else 0: one row of the line contrast.
template <typename T>
MONOSL_ROW_KERNEL void RaisedAboveBoth(const T* a, const T* b, const T* c, int width, T* out) {
  for (int i = 0; i < width; ++i) {
    const T side = std::max(a[i], c[i]);
    out[i] = static_cast<T>(b[i] > side ? b[i] - side : 0);
  }
}

// The same on rows of sums over `along` columns, divided back (rounded) to the signal's units.
template <typename S, typename T>
void RaisedAboveBothSums(const S* a, const S* b, const S* c, int width, int along, T* out) {
  const S half = static_cast<S>(along / 2);
  for (int i = 0; i < width; ++i) {
    const S side = std::max(a[i], c[i]);
    out[i] = static_cast<T>(b[i] > side ? (b[i] - side + half) / along : 0);
  }
}

// Sums over `along` columns centred on each column (the row's ends repeated).
template <typename T, typename S>
void BoxSums(const T* row, int width, int along, S* out) {
  const int left = along / 2, right = along - 1 - left;
  S sum = 0;
  for (int k = -left; k <= right; ++k) sum += row[std::clamp(k, 0, width - 1)];
  for (int x = 0; x < width; ++x) {
    out[x] = sum;
    sum += row[std::min(width - 1, x + right + 1)];
    sum -= row[std::max(0, x - left)];
  }
}

template <typename T>
cv::Mat Contrast(const cv::Mat& signal, int reach, int along) {
  cv::Mat out = cv::Mat::zeros(signal.size(), signal.type());
  const int width = signal.cols;
  if (signal.rows <= 2 * reach) return out;
  if (along <= 1) {
    for (int y = reach; y < signal.rows - reach; ++y) {
      RaisedAboveBoth(signal.ptr<T>(y - reach), signal.ptr<T>(y), signal.ptr<T>(y + reach), width, out.ptr<T>(y));
    }
    return out;
  }
  // Sums over `along` columns, kept for the 2·reach + 1 rows in use.
  using S = uint32_t;
  const int ring = 2 * reach + 1;
  std::vector<S> sums(static_cast<size_t>(ring) * width);
  auto row_sums = [&](int y) { return sums.data() + static_cast<size_t>(y % ring) * width; };
  for (int y = 0; y < std::min(signal.rows, ring); ++y) BoxSums(signal.ptr<T>(y), width, along, row_sums(y));
  for (int y = reach; y < signal.rows - reach; ++y) {
    RaisedAboveBothSums(row_sums(y - reach), row_sums(y), row_sums(y + reach), width, along, out.ptr<T>(y));
    const int next = y + reach + 1;  // the row the next step needs, in the slot of the one it no longer does
    if (next < signal.rows) BoxSums(signal.ptr<T>(next), width, along, row_sums(next));
  }
  return out;
}

template <typename T>
double GuessSigma(const cv::Mat& m) {
  const int step = std::max(1, m.cols / kSampleColumns);
  std::vector<int> columns;
  for (int x = step / 2; x < m.cols; x += step) columns.push_back(x);
  // The brightest pixel of each sampled column, row by row (the memory's order).
  std::vector<T> top(columns.size(), 0);
  std::vector<int> peak(columns.size(), 0);
  for (int y = 0; y < m.rows; ++y) {
    const T* row = m.ptr<T>(y);
    for (size_t k = 0; k < columns.size(); ++k) {
      if (row[columns[k]] > top[k]) {
        top[k] = row[columns[k]];
        peak[k] = y;
      }
    }
  }
  std::vector<double> widths;
  for (size_t k = 0; k < columns.size(); ++k) {
    if (top[k] == 0) continue;
    const int x = columns[k];
    const int y0 = std::max(0, peak[k] - kWidthWindow), y1 = std::min(m.rows - 1, peak[k] + kWidthWindow);
    double low = top[k];
    for (int y = y0; y <= y1; ++y) low = std::min<double>(low, m.ptr<T>(y)[x]);
    double sum = 0, moment = 0, second = 0;
    for (int y = y0; y <= y1; ++y) {
      const double v = m.ptr<T>(y)[x] - low;
      sum += v;
      moment += v * (y - peak[k]);
      second += v * (y - peak[k]) * (y - peak[k]);
    }
    if (sum <= 0) continue;
    const double mean = moment / sum;
    widths.push_back(std::sqrt(std::max(0.0, second / sum - mean * mean)));
  }
  if (widths.empty()) return 1.5;
  const size_t k = static_cast<size_t>(kThinQuantile * (widths.size() - 1));
  std::nth_element(widths.begin(), widths.begin() + k, widths.end());
  return widths[k];
}

}  // namespace

cv::Mat LineContrast(const cv::Mat& signal, int reach, int along) {
  return signal.depth() == CV_8U ? Contrast<uint8_t>(signal, reach, along) : Contrast<uint16_t>(signal, reach, along);
}

int LineContrastReach(double sigma_px) {
  return std::clamp(static_cast<int>(std::ceil(kReachSigmas * sigma_px)), kMinReach, kMaxReach);
}

double GuessStripeSigma(const cv::Mat& signal) {
  return signal.depth() == CV_8U ? GuessSigma<uint8_t>(signal) : GuessSigma<uint16_t>(signal);
}

}  // namespace monosl::stripe
