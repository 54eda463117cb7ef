#pragma once

#include <opencv2/core.hpp>
#include <vector>

#include "monosl/stripe/stripe_types.h"

namespace monosl::stripe {

// One sub-pixel centre of a stripe crossing an image column.
struct Centre {
  bool ok = false;
  double x = 0, y = 0;      // the point (Steger's may sit a fraction of a pixel off the column)
  float intensity = 0;      // peak above the local background
  float width = 0;          // Gaussian σ of the profile (px)
  bool saturated = false;
};

// Gaussian-smoothed vertical sums (value, first and second derivative) of
// image columns at given rows, kept between calls: neighbouring columns of a
// stripe share all but one column of Steger's filter support. One per frame.
class VerticalSumCache {
 public:
  struct Entry {
    int x = -1, y = -1;
    float s0 = 0, s1 = 0, s2 = 0;
  };
  Entry& Slot(int x, int y) { return entries_[(static_cast<unsigned>(x) * 2654435761u ^ static_cast<unsigned>(y) * 40503u) & kMask]; }

 private:
  static constexpr unsigned kSize = 1u << 14;
  static constexpr unsigned kMask = kSize - 1;
  std::vector<Entry> entries_ = std::vector<Entry>(kSize);
};

// Sub-pixel centre estimators across a stripe that runs along the image rows.
class CentreEstimator {
 public:
  // `sigma_px` is the stripe profile's expected σ: it sets the centre-of-mass
  // window and Steger's smoothing (a filter matched to the profile).
  CentreEstimator(Estimator kind, double sigma_px, int max_value);

  // The centre in column x of the stripe whose brightest pixel there lies in
  // rows [y0, y1]. `cache` (one per frame) speeds up Steger; may be null.
  Centre Estimate(const cv::Mat& signal, int x, int y0, int y1, VerticalSumCache* cache = nullptr) const;
  Estimator kind() const { return kind_; }
  double sigma() const { return sigma_; }

 private:
  template <typename T> Centre EstimateT(const cv::Mat& signal, int x, int y0, int y1, VerticalSumCache* cache) const;
  template <typename T> Centre ClippedCentre(const cv::Mat& signal, int x, int peak) const;
  template <typename T> Centre CentreOfMass(const cv::Mat& signal, int x, int y, double background) const;
  template <typename T> Centre Gaussian3(const cv::Mat& signal, int x, int y, double background) const;
  template <typename T> Centre Steger(const cv::Mat& signal, int x, int y, double background, VerticalSumCache* cache) const;
  struct Responses {
    double r = 0, rx = 0, ry = 0, rxx = 0, rxy = 0, ryy = 0;
  };
  // The smoothed value and its derivatives across the stripe at (x, y); with
  // `full` also those along it, for the Hessian.
  template <typename T> Responses ResponsesAt(const cv::Mat& signal, int x, int y, VerticalSumCache* cache, bool full) const;
  template <typename T> void VerticalSums(const cv::Mat& signal, int column, int y, float* s0, float* s1, float* s2) const;

  Estimator kind_;
  double sigma_;
  int max_value_;
  int window_;  // centre-of-mass half window (px)
  int radius_;  // Steger kernel radius (px)
  std::vector<float> g0_, g1_, g2_;  // pixel-integrated Gaussian and its derivatives, index k + radius
};

// Measures the stripes' profile σ from a sample of their columns (the median
// second moment), for estimators that need it when the user gave none.
double MeasureStripeSigma(const cv::Mat& signal, const std::vector<int>& xs, const std::vector<int>& ys);

}  // namespace monosl::stripe
