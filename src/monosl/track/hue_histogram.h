#pragma once

#include <opencv2/core.hpp>
#include <vector>

namespace monosl::track {

// The thesis's colour model (3.2.1.1, 3.2.2.1): a histogram of hue (the H of
// HSV) over the pixels of a region that are coloured enough to have a hue
// (saturation and value above small floors, as in OpenCV's CamShift demo).
struct HueOptions {
  int bins = 45;
  int min_saturation = 30;  // of 255
  int min_value = 10;       // of 255
  void Check() const;       // throws monosl::Error naming the field and its range
};

// The last bin holds the region's pixels without a hue (grey, dark), so a
// region that is half background compares as half unlike a coloured target.
class HueHistogram {
 public:
  HueHistogram() = default;
  explicit HueHistogram(int bins) : p_(bins + 1, 0.0) {}

  // From an HSV image (OpenCV's 8-bit H in 0…179) inside `mask` (CV_8U,
  // non-zero = inside; empty = all of it). Sums to 1, or is all zero for an
  // empty region.
  static HueHistogram FromHsv(const cv::Mat& hsv, const cv::Mat& mask, const HueOptions& options);

  // Bhattacharyya coefficient ρ = Σ √(p_u q_u) (thesis eq. 3-20): 1 for the same distribution, 0 for disjoint ones.
  double Bhattacharyya(const HueHistogram& other) const;
  // The same over the hues alone (both histograms without their pixels that
  // have no hue): how alike the coloured parts are, however much of a region
  // a grey occluder hides. 0 when either has no coloured pixel.
  double HueBhattacharyya(const HueHistogram& other) const;
  // q ← (1 − rate) q + rate p, renormalised (the model update of 3.2.3).
  void BlendTowards(const HueHistogram& other, double rate);
  bool empty() const;
  double colourless() const { return p_.empty() ? 0.0 : p_.back(); }  // share of pixels without a hue
  int bins() const { return static_cast<int>(p_.size()) - 1; }
  const std::vector<double>& values() const { return p_; }

  // Per-pixel probability of the model, 0…255 (the back-projection b_xy of
  // eq. 3-1 … 3-4, scaled so the most likely hue is 255); pixels without a
  // hue get 0.
  cv::Mat BackProject(const cv::Mat& hsv, const HueOptions& options) const;

 private:
  std::vector<double> p_;
};

}  // namespace monosl::track
