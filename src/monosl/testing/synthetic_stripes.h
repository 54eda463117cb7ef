#pragma once

#include <cstdint>
#include <opencv2/core.hpp>
#include <vector>

namespace monosl::testing {

// A straight stripe with a Gaussian profile across it and sharp ends along it.
struct SyntheticLine {
  double y0 = 100;        // centre row at x = 0
  double slope = 0.0;     // dy/dx
  double x_start = -1e9;  // sub-pixel ends (pixel-integrated: the edge column is partly lit)
  double x_end = 1e9;
  double amplitude = 200; // peak above the background
  double sigma = 1.5;     // profile σ across the stripe (px)
  double CentreAt(double x) const { return y0 + slope * x; }
};

// An image of known stripes for checking centre estimators against their
// Cramér–Rao bound: point-sampled Gaussian profiles on a flat background,
// i.i.d. Gaussian noise, quantised to 8 or 16 bits with saturation.
cv::Mat MakeSyntheticStripes(int width, int height, const std::vector<SyntheticLine>& lines, double background,
                             double noise_sigma, uint64_t seed, int depth = CV_16U);

// Cramér–Rao bound on the centre of a sampled Gaussian profile of σ `sigma`
// px and peak-to-noise ratio `snr` (Hagen, Kupinski & Dereniak 2007): px.
double CentreCramerRaoBound(double sigma, double snr);

}  // namespace monosl::testing
