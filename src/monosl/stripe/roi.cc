#include "monosl/stripe/roi.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <vector>

namespace monosl::stripe {
namespace {

constexpr int kBlock = 16;
constexpr int kBrightCount = 1;  // sampled pixels above the threshold that make a block bright
constexpr int kMinRunBlocks = 4; // bright structures shorter than this many blocks along the stripes are not stripes
// How far (fraction of the image side) beyond its border the window looks for more stripes.
constexpr double kReachFraction = 0.25;

template <typename T>
std::vector<int> BrightCounts(const cv::Mat& signal, double threshold, int blocks_x, int blocks_y) {
  std::vector<int> counts(static_cast<size_t>(blocks_x) * blocks_y, 0);
  const T t = static_cast<T>(std::min(threshold, static_cast<double>(sizeof(T) == 1 ? 255 : 65535)));
  // Every second row and fourth column: stripes run along the rows of the
  // working image, so any stripe wider than a pixel leaves its mark.
  for (int y = 0; y < signal.rows; y += 2) {
    const T* row = signal.ptr<T>(y);
    int* block_row = &counts[static_cast<size_t>(y / kBlock) * blocks_x];
    for (int x = 0; x < signal.cols; x += 4) {
      if (row[x] > t) ++block_row[x / kBlock];
    }
  }
  return counts;
}

// The 8-connected components of the bright blocks: per block, its
// component's root (−1 for a dark block).
std::vector<int> BlockComponents(int bx, int by, const std::vector<int>& counts) {
  std::vector<int> parent(counts.size());
  for (size_t i = 0; i < parent.size(); ++i) parent[i] = static_cast<int>(i);
  std::function<int(int)> find = [&](int a) { return parent[a] == a ? a : parent[a] = find(parent[a]); };
  auto bright = [&](int i, int j) { return counts[static_cast<size_t>(j) * bx + i] >= kBrightCount; };
  for (int j = 0; j < by; ++j) {
    for (int i = 0; i < bx; ++i) {
      if (!bright(i, j)) continue;
      const int here = j * bx + i;
      for (const auto& [di, dj] : {std::pair{-1, 0}, std::pair{-1, -1}, std::pair{0, -1}, std::pair{1, -1}}) {
        const int ni = i + di, nj = j + dj;
        if (ni >= 0 && ni < bx && nj >= 0 && bright(ni, nj)) parent[find(here)] = find(nj * bx + ni);
      }
    }
  }
  std::vector<int> root(counts.size(), -1);
  for (int j = 0; j < by; ++j)
    for (int i = 0; i < bx; ++i)
      if (bright(i, j)) root[static_cast<size_t>(j) * bx + i] = find(j * bx + i);
  return root;
}

// Leaves bright only the blocks of bright structures that run at least
// kMinRunBlocks along the stripes (8-connected blocks): a lamp, a glint or a
// speck of texture does not, and cannot draw the window from the stripes.
void KeepStripeLikeBlocks(int bx, int by, std::vector<int>* counts) {
  const std::vector<int> root = BlockComponents(bx, by, *counts);
  std::vector<int> low(counts->size(), bx), high(counts->size(), -1);
  for (int j = 0; j < by; ++j) {
    for (int i = 0; i < bx; ++i) {
      const int r = root[static_cast<size_t>(j) * bx + i];
      if (r < 0) continue;
      low[r] = std::min(low[r], i);
      high[r] = std::max(high[r], i);
    }
  }
  for (size_t k = 0; k < counts->size(); ++k) {
    if (root[k] >= 0 && high[root[k]] - low[root[k]] + 1 < kMinRunBlocks) (*counts)[k] = 0;
  }
}

std::vector<int> Counts(const cv::Mat& m, double threshold, int bx, int by) {
  return m.depth() == CV_8U ? BrightCounts<uint8_t>(m, threshold, bx, by) : BrightCounts<uint16_t>(m, threshold, bx, by);
}

}  // namespace

cv::Rect SelectRoi(const cv::Mat& signal, double threshold, double window_fraction) {
  const cv::Rect full(0, 0, signal.cols, signal.rows);
  const int bx = (signal.cols + kBlock - 1) / kBlock, by = (signal.rows + kBlock - 1) / kBlock;
  std::vector<int> counts = Counts(signal, threshold, bx, by);
  KeepStripeLikeBlocks(bx, by, &counts);
  auto bright = [&](int i, int j) { return counts[static_cast<size_t>(j) * bx + i] >= kBrightCount; };

  // Window in block units: [x0, x1) × [y0, y1).
  const int w = std::max(1, static_cast<int>(std::round(window_fraction * bx)));
  const int h = std::max(1, static_cast<int>(std::round(window_fraction * by)));
  double cx = 0.5 * bx, cy = 0.5 * by;
  auto centroid = [&](int x0, int y0, int x1, int y1, double* mx, double* my) {
    double sum = 0, sx = 0, sy = 0;
    for (int j = std::max(0, y0); j < std::min(by, y1); ++j) {
      for (int i = std::max(0, x0); i < std::min(bx, x1); ++i) {
        if (!bright(i, j)) continue;
        const double c = counts[static_cast<size_t>(j) * bx + i];
        sum += c;
        sx += c * (i + 0.5);
        sy += c * (j + 0.5);
      }
    }
    if (sum == 0) return false;
    *mx = sx / sum;
    *my = sy / sum;
    return true;
  };
  double mx, my;
  if (!centroid(static_cast<int>(cx - 0.5 * w), static_cast<int>(cy - 0.5 * h), static_cast<int>(cx + 0.5 * w),
                static_cast<int>(cy + 0.5 * h), &mx, &my)) {
    // Nothing bright at the centre: start from the centroid of the whole frame.
    if (!centroid(0, 0, bx, by, &mx, &my)) return full;
  }
  for (int iteration = 0; iteration < 30; ++iteration) {
    const double shift = std::hypot(mx - cx, my - cy);
    cx = std::clamp(mx, 0.5 * w, bx - 0.5 * w);
    cy = std::clamp(my, 0.5 * h, by - 0.5 * h);
    if (shift < 0.5) break;
    if (!centroid(static_cast<int>(cx - 0.5 * w), static_cast<int>(cy - 0.5 * h), static_cast<int>(cx + 0.5 * w),
                  static_cast<int>(cy + 0.5 * h), &mx, &my)) {
      break;
    }
  }
  int x0 = std::max(0, static_cast<int>(cx - 0.5 * w)), x1 = std::min(bx, x0 + w);
  int y0 = std::max(0, static_cast<int>(cy - 0.5 * h)), y1 = std::min(by, y0 + h);

  // Grow while bright blocks lie within reach outside the window: the other
  // lines of a multi-line laser are a stripe spacing away, dark in between.
  const int reach_x = std::max(1, static_cast<int>(kReachFraction * bx));
  const int reach_y = std::max(1, static_cast<int>(kReachFraction * by));
  auto bright_columns = [&](int from, int to) {  // any bright block in columns [from, to) within the window's rows
    for (int i = std::max(0, from); i < std::min(bx, to); ++i)
      for (int j = y0; j < y1; ++j) if (bright(i, j)) return true;
    return false;
  };
  auto bright_rows = [&](int from, int to) {
    for (int j = std::max(0, from); j < std::min(by, to); ++j)
      for (int i = x0; i < x1; ++i) if (bright(i, j)) return true;
    return false;
  };
  for (bool grew = true; grew;) {
    grew = false;
    if (x0 > 0 && bright_columns(x0 - reach_x, x0)) { --x0; grew = true; }
    if (x1 < bx && bright_columns(x1, x1 + reach_x)) { ++x1; grew = true; }
    if (y0 > 0 && bright_rows(y0 - reach_y, y0)) { --y0; grew = true; }
    if (y1 < by && bright_rows(y1, y1 + reach_y)) { ++y1; grew = true; }
  }
  // One block of margin, so stripe profiles and ends are whole.
  x0 = std::max(0, x0 - 1);
  y0 = std::max(0, y0 - 1);
  x1 = std::min(bx, x1 + 1);
  y1 = std::min(by, y1 + 1);
  const cv::Rect roi(x0 * kBlock, y0 * kBlock, (x1 - x0) * kBlock, (y1 - y0) * kBlock);
  return roi & full;
}

int CountBrightSpots(const cv::Mat& signal, double level, const cv::Mat& line_contrast, double line_threshold) {
  const int bx = (signal.cols + kBlock - 1) / kBlock, by = (signal.rows + kBlock - 1) / kBlock;
  const std::vector<int> bright = Counts(signal, level, bx, by);
  std::vector<int> lines = Counts(line_contrast, line_threshold, bx, by);
  KeepStripeLikeBlocks(bx, by, &lines);  // a glow's rim holds specks of line contrast, not a line
  const std::vector<int> root = BlockComponents(bx, by, bright);
  std::vector<bool> holds_a_line(root.size(), false), seen(root.size(), false);
  for (size_t k = 0; k < root.size(); ++k) {
    if (root[k] >= 0 && lines[k] >= kBrightCount) holds_a_line[root[k]] = true;
  }
  int spots = 0;
  for (size_t k = 0; k < root.size(); ++k) {
    if (root[k] < 0 || seen[root[k]]) continue;
    seen[root[k]] = true;
    spots += !holds_a_line[root[k]];
  }
  return spots;
}

}  // namespace monosl::stripe
