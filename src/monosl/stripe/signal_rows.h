#pragma once

// The row kernels of the laser signal: one work row from a frame's rows, in
// two steps that each run at memory speed. First the colours a rule needs
// are gathered into stride-1 rows (from interleaved BGR/BGRA pixels or from
// a Bayer mosaic's sites); then the rule combines those rows. Every loop has
// a fixed stride and no branch, so the compiler vectorises it.
#include <opencv2/core.hpp>

#include <algorithm>
#include <cstdint>
#include <limits>

#include "monosl/core/bayer.h"
#include "monosl/core/laser_colour.h"

// Each kernel is built twice on x86-64, for AVX2 and for the baseline, and
// the CPU picks at load time: strided gathers and 32-bit products are several
// times faster with AVX2. (GCC only: clang does not clone templates.)
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define MONOSL_ROW_KERNEL __attribute__((target_clones("avx2", "default")))
#else
#define MONOSL_ROW_KERNEL
#endif

namespace monosl::stripe::rows {

// Channel index of a colour in OpenCV's BGR order.
inline int BgrIndex(LaserColour c) { return c == LaserColour::kRed ? 2 : c == LaserColour::kGreen ? 1 : 0; }

template <typename T, int kChannels>
MONOSL_ROW_KERNEL void GatherInterleaved(const T* row, int channel, int width, T* out) {
  const T* p = row + channel;
  for (int i = 0; i < width; ++i) out[i] = p[static_cast<ptrdiff_t>(i) * kChannels];
}

// One site per 2×2 cell: every second value of a mosaic row from `first`.
template <typename T>
MONOSL_ROW_KERNEL void GatherSites(const T* row, int first, int width, T* out) {
  const T* p = row + first;
  for (int i = 0; i < width; ++i) out[i] = p[2 * i];
}

// Green's two sites of each cell, averaged (rounded).
template <typename T>
MONOSL_ROW_KERNEL void GatherTwoSites(const T* row_a, int first_a, const T* row_b, int first_b, int width, T* out) {
  const T* a = row_a + first_a;
  const T* b = row_b + first_b;
  for (int i = 0; i < width; ++i) out[i] = static_cast<T>((a[2 * i] + b[2 * i] + 1) >> 1);
}

// All three colours of interleaved BGR or BGRA pixels, in one pass.
template <typename T, int kChannels>
MONOSL_ROW_KERNEL void Deinterleave(const T* row, int width, T* b, T* g, T* r) {
  for (int i = 0; i < width; ++i) {
    const T* p = row + static_cast<ptrdiff_t>(i) * kChannels;
    b[i] = p[0];
    g[i] = p[1];
    r[i] = p[2];
  }
}

// The frame rows behind one work row: one interleaved colour row, or the
// two mosaic rows of a row of Bayer cells.
template <typename T>
struct SourceRows {
  const T* rows[2] = {nullptr, nullptr};
  int channels = 1;                       // of interleaved pixels
  BayerPattern bayer = BayerPattern::kNone;
};

// One colour of a work row (work pixels): the channel of interleaved
// pixels, or the colour's sites in the Bayer cells.
template <typename T>
void GatherColour(const SourceRows<T>& s, LaserColour colour, int width, T* out) {
  if (s.bayer == BayerPattern::kNone) {
    if (s.channels == 4) {
      GatherInterleaved<T, 4>(s.rows[0], BgrIndex(colour), width, out);
    } else {
      GatherInterleaved<T, 3>(s.rows[0], BgrIndex(colour), width, out);
    }
    return;
  }
  const Eigen::Vector2i site = BayerSite(s.bayer, colour);
  if (colour == LaserColour::kGreen) {
    GatherTwoSites(s.rows[site.y()], site.x(), s.rows[1 - site.y()], 1 - site.x(), width, out);
  } else {
    GatherSites(s.rows[site.y()], site.x(), width, out);
  }
}

// All three colours of a work row.
template <typename T>
void GatherColours(const SourceRows<T>& s, int width, T* b, T* g, T* r) {
  if (s.bayer != BayerPattern::kNone) {
    GatherColour(s, LaserColour::kBlue, width, b);
    GatherColour(s, LaserColour::kGreen, width, g);
    GatherColour(s, LaserColour::kRed, width, r);
  } else if (s.channels == 4) {
    Deinterleave<T, 4>(s.rows[0], width, b, g, r);
  } else {
    Deinterleave<T, 3>(s.rows[0], width, b, g, r);
  }
}

// The largest value of each chunk of `chunk` values of a row.
template <typename T>
void ChunkMaxima(const T* row, int width, int chunk, T* maxima) {
  for (int start = 0, c = 0; start < width; start += chunk, ++c) {
    const T* p = row + start;
    const int n = std::min(chunk, width - start);
    T top = 0;
    for (int i = 0; i < n; ++i) top = std::max(top, p[i]);
    maxima[c] = top;
  }
}

// a − m + pedestal within the type's range, in saturating steps and no
// wider type: (a ⊖ m) ⊕ pedestal ⊖ (m ⊖ a), where one of a ⊖ m and m ⊖ a is 0.
template <typename T>
inline T DifferenceOnPedestalAt(T a, T m, T pedestal) {
  const T smaller = std::min(a, m);
  const T up = static_cast<T>(a - smaller), down = static_cast<T>(m - smaller);
  const T raised = static_cast<T>(std::min(up, static_cast<T>(std::numeric_limits<T>::max() - pedestal)) + pedestal);
  return static_cast<T>(raised - std::min(raised, down));
}

// a − b on a pedestal: a − b + pedestal, within the type's range.
template <typename T>
MONOSL_ROW_KERNEL void DifferenceOnPedestal(const T* a, const T* b, int width, int pedestal, T* out) {
  const T p = static_cast<T>(pedestal);
  for (int i = 0; i < width; ++i) out[i] = DifferenceOnPedestalAt(a[i], b[i], p);
}

// The median of three values, in four min/max operations.
template <typename T>
inline T Median3(T a, T b, T c) {
  return std::max(std::min(a, b), std::min(std::max(a, b), c));
}

// Three rows sorted value by value: low ≤ middle ≤ high at every column.
template <typename T>
MONOSL_ROW_KERNEL void SortRows(const T* __restrict above, const T* __restrict row, const T* __restrict below, int width,
                                T* __restrict low, T* __restrict middle, T* __restrict high) {
  for (int i = 0; i < width; ++i) {
    const T a = std::min(above[i], row[i]), b = std::max(above[i], row[i]);
    low[i] = std::min(a, below[i]);
    high[i] = std::max(b, below[i]);
    middle[i] = std::max(a, std::min(b, below[i]));
  }
}

// The median of nine values given as three sorted columns: the median of
// the largest low, the median middle and the smallest high (Paeth).
template <typename T>
inline T MedianOfSortedColumns(T low0, T low1, T low2, T middle0, T middle1, T middle2, T high0, T high1, T high2) {
  return Median3(std::max(std::max(low0, low1), low2), Median3(middle0, middle1, middle2), std::min(std::min(high0, high1), high2));
}

// a − m on a pedestal, within the type's range, where m is b's 3×3 median
// given as its columns sorted (SortRows). The first and last values take
// their own column for the missing neighbour, as an image's replicated border.
template <typename T>
MONOSL_ROW_KERNEL void DifferenceOverMedianOnPedestal(const T* __restrict a, const T* __restrict low, const T* __restrict middle,
                                                      const T* __restrict high, int width, int pedestal, T* __restrict out) {
  const T p = static_cast<T>(pedestal);
  const int last = width - 1;
  for (int i = 0; i <= last; i += std::max(last, 1)) {  // the first and the last value
    const int l = std::max(i - 1, 0), r = std::min(i + 1, last);
    const T m = MedianOfSortedColumns(low[l], low[i], low[r], middle[l], middle[i], middle[r], high[l], high[i], high[r]);
    out[i] = DifferenceOnPedestalAt(a[i], m, p);
  }
  for (int i = 1; i < last; ++i) {
    const T m = MedianOfSortedColumns(low[i - 1], low[i], low[i + 1], middle[i - 1], middle[i], middle[i + 1], high[i - 1], high[i], high[i + 1]);
    out[i] = DifferenceOnPedestalAt(a[i], m, p);
  }
}

// A gain of the chromatic rule in fixed point, in units of 1/256.
inline uint32_t FixedGain(double gain) { return static_cast<uint32_t>(gain * 256.0 + 0.5); }

// A value times a FixedGain, in units of the value: (value · gain) >> 8.
// For 8-bit values this is the high half of a 16-bit product, (value · 256 ·
// gain) >> 16, exact and twice as wide per vector as 32-bit products.
inline uint32_t Scaled(uint8_t value, uint32_t gain) {
  return (static_cast<uint32_t>(static_cast<uint16_t>(value << 8)) * static_cast<uint16_t>(gain)) >> 16;
}
inline uint32_t Scaled(uint16_t value, uint32_t gain) { return (value * gain) >> 8; }

// The laser's colour minus the brighter of the other two, each scaled by its
// gain (FixedGain, at most 4), clamped to [0, max_value]. Where another colour
// saturates, its true level is unknown: the light there is white (a lamp, a
// glint, a saturating stray light), not the laser's, and the value is 0.
template <typename T>
MONOSL_ROW_KERNEL void Chromatic(const T* laser, const T* other1, const T* other2, const uint32_t gains[3], int width,
                                 int max_value, T* out) {
  const uint32_t g0 = gains[0], g1 = gains[1], g2 = gains[2], top = static_cast<uint32_t>(max_value);
  const T saturated = static_cast<T>(max_value);
  for (int i = 0; i < width; ++i) {
    const uint32_t l = Scaled(laser[i], g0);
    const uint32_t o = std::max(Scaled(other1[i], g1), Scaled(other2[i], g2));
    const bool white = std::max(other1[i], other2[i]) >= saturated;
    out[i] = static_cast<T>(white ? 0 : std::min<uint32_t>(l > o ? l - o : 0, top));
  }
}

// The mean of three colours.
template <typename T>
MONOSL_ROW_KERNEL void WhiteMean(const T* b, const T* g, const T* r, int width, T* out) {
  for (int i = 0; i < width; ++i) out[i] = static_cast<T>((b[i] + g[i] + r[i]) / 3);
}

}  // namespace monosl::stripe::rows
