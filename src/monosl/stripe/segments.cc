#include "monosl/stripe/segments.h"

#include <algorithm>
#include <numeric>

#include "monosl/core/union_find.h"

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace monosl::stripe {
namespace {

struct Run {
  int y, x0, x1;  // x1 inclusive
  int label;
};

// Appends the runs of pixels above `t` in row[x_begin, x_end) to `runs`.
template <typename T>
void ScanRow(const T* row, int y, int x_begin, int x_end, T t, std::vector<Run>* runs) {
  int x = x_begin;
  int run_start = -1;
  auto close = [&](int end) {
    runs->push_back({y, run_start, end, -1});
    run_start = -1;
  };
#if defined(__SSE2__)
  // Skip 16 (8-bit) or 8 (16-bit) pixels at a time while none is above the threshold.
  constexpr int kLanes = 16 / sizeof(T);
  while (x + kLanes <= x_end) {
    int mask;
    const __m128i v = _mm_loadu_si128(reinterpret_cast<const __m128i*>(row + x));
    if constexpr (sizeof(T) == 1) {
      const __m128i bias = _mm_set1_epi8(static_cast<char>(0x80));
      const __m128i limit = _mm_set1_epi8(static_cast<char>(t ^ 0x80));
      mask = _mm_movemask_epi8(_mm_cmpgt_epi8(_mm_xor_si128(v, bias), limit));
    } else {
      const __m128i bias = _mm_set1_epi16(static_cast<short>(0x8000));
      const __m128i limit = _mm_set1_epi16(static_cast<short>(t ^ 0x8000));
      mask = _mm_movemask_epi8(_mm_cmpgt_epi16(_mm_xor_si128(v, bias), limit));
    }
    if (mask == 0 && run_start < 0) {
      x += kLanes;
      continue;
    }
    if (mask == (sizeof(T) == 1 ? 0xFFFF : 0xFFFF) && run_start >= 0) {
      x += kLanes;
      continue;
    }
    for (int k = 0; k < kLanes; ++k, ++x) {
      const bool above = row[x] > t;
      if (above && run_start < 0) run_start = x;
      if (!above && run_start >= 0) close(x - 1);
    }
  }
#endif
  for (; x < x_end; ++x) {
    const bool above = row[x] > t;
    if (above && run_start < 0) run_start = x;
    if (!above && run_start >= 0) close(x - 1);
  }
  if (run_start >= 0) close(x_end - 1);
}

template <typename T>
SegmentSet Find(const cv::Mat& signal, const cv::Rect& roi, double threshold, double min_area) {
  const double max_level = sizeof(T) == 1 ? 255.0 : 65535.0;
  SegmentSet out;
  if (threshold >= max_level) return out;
  const T t = static_cast<T>(threshold);
  std::vector<Run> runs;
  runs.reserve(4096);
  UnionFind labels;
  size_t previous_begin = 0, previous_end = 0;
  for (int y = roi.y; y < roi.y + roi.height; ++y) {
    const size_t begin = runs.size();
    ScanRow<T>(signal.ptr<T>(y), y, roi.x, roi.x + roi.width, t, &runs);
    // Label against the previous row's runs (8-connected: touching diagonally counts).
    size_t p = previous_begin;
    for (size_t i = begin; i < runs.size(); ++i) {
      Run& r = runs[i];
      while (p < previous_end && runs[p].x1 < r.x0 - 1) ++p;
      for (size_t q = p; q < previous_end && runs[q].x0 <= r.x1 + 1; ++q) {
        if (r.label < 0) {
          r.label = runs[q].label;
        } else {
          labels.Join(r.label, runs[q].label);
        }
      }
      if (r.label < 0) r.label = labels.Add();
    }
    previous_begin = (runs.size() > begin) ? begin : runs.size();
    previous_end = runs.size();
  }

  // Areas per root; keep the regions of at least `min_area` pixels.
  std::vector<int> area(labels.size(), 0);
  for (Run& r : runs) {
    r.label = labels.Find(r.label);
    area[r.label] += r.x1 - r.x0 + 1;
  }
  std::vector<int> kept_index(labels.size(), -1);
  for (size_t l = 0; l < area.size(); ++l) {
    if (area[l] == 0) continue;
    if (area[l] >= min_area) {
      kept_index[l] = static_cast<int>(out.blob_area.size());
      out.blob_area.push_back(area[l]);
    } else {
      ++out.rejected_blobs;
    }
  }

  // Column segments of the kept regions: per column, the open segment's
  // last row; a run that continues it extends it, otherwise a new one opens.
  const int width = roi.width;
  std::vector<int> open_segment(width, -1);
  std::vector<ColumnSegment> segments;
  for (const Run& r : runs) {
    const int blob = kept_index[r.label];
    if (blob < 0) continue;
    for (int x = r.x0; x <= r.x1; ++x) {
      int& open = open_segment[x - roi.x];
      if (open >= 0 && segments[open].y1 == r.y - 1 && segments[open].blob == blob) {
        segments[open].y1 = r.y;
      } else {
        open = static_cast<int>(segments.size());
        segments.push_back({x, r.y, r.y, blob});
      }
    }
  }
  // Counting sort by column (segments of a column are already in row order).
  std::vector<int> column_count(width + 1, 0);
  for (const ColumnSegment& s : segments) ++column_count[s.x - roi.x + 1];
  std::partial_sum(column_count.begin(), column_count.end(), column_count.begin());
  out.segments.resize(segments.size());
  for (const ColumnSegment& s : segments) out.segments[column_count[s.x - roi.x]++] = s;
  return out;
}

}  // namespace

SegmentSet FindSegments(const cv::Mat& signal, const cv::Rect& roi, double threshold, double min_area) {
  return signal.depth() == CV_8U ? Find<uint8_t>(signal, roi, threshold, min_area)
                                 : Find<uint16_t>(signal, roi, threshold, min_area);
}

}  // namespace monosl::stripe
