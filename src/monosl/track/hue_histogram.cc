#include "monosl/track/hue_histogram.h"

#include <algorithm>
#include <cmath>

#include "monosl/core/option_check.h"

namespace monosl::track {

void HueOptions::Check() const {
  const OptionCheck check("hue options");
  check.Range("bins", bins, 4, 180);
  check.Range("min_saturation", min_saturation, 0, 255);
  check.Range("min_value", min_value, 0, 255);
}

HueHistogram HueHistogram::FromHsv(const cv::Mat& hsv, const cv::Mat& mask, const HueOptions& options) {
  HueHistogram h(options.bins);
  double total = 0;
  for (int y = 0; y < hsv.rows; ++y) {
    const cv::Vec3b* row = hsv.ptr<cv::Vec3b>(y);
    const uint8_t* m = mask.empty() ? nullptr : mask.ptr<uint8_t>(y);
    for (int x = 0; x < hsv.cols; ++x) {
      if (m && !m[x]) continue;
      const bool coloured = row[x][1] >= options.min_saturation && row[x][2] >= options.min_value;
      h.p_[coloured ? std::min(options.bins - 1, row[x][0] * options.bins / 180) : options.bins] += 1.0;
      total += 1.0;
    }
  }
  if (total > 0) {
    for (double& v : h.p_) v /= total;
  }
  return h;
}

double HueHistogram::Bhattacharyya(const HueHistogram& other) const {
  if (p_.size() != other.p_.size()) return 0.0;
  double rho = 0;
  for (size_t u = 0; u < p_.size(); ++u) rho += std::sqrt(p_[u] * other.p_[u]);
  return std::min(1.0, rho);
}

void HueHistogram::BlendTowards(const HueHistogram& other, double rate) {
  if (other.empty() || other.p_.size() != p_.size()) return;
  double total = 0;
  for (size_t u = 0; u < p_.size(); ++u) {
    p_[u] = (1 - rate) * p_[u] + rate * other.p_[u];
    total += p_[u];
  }
  if (total > 0) {
    for (double& v : p_) v /= total;
  }
}

bool HueHistogram::empty() const {
  return std::all_of(p_.begin(), p_.end(), [](double v) { return v == 0.0; });
}

cv::Mat HueHistogram::BackProject(const cv::Mat& hsv, const HueOptions& options) const {
  cv::Mat out(hsv.size(), CV_8U, cv::Scalar(0));
  const double peak = p_.empty() ? 0.0 : *std::max_element(p_.begin(), p_.end() - 1);
  if (peak <= 0) return out;
  uint8_t lut[180];
  for (int h = 0; h < 180; ++h) lut[h] = static_cast<uint8_t>(std::lround(255.0 * p_[std::min(options.bins - 1, h * options.bins / 180)] / peak));
  for (int y = 0; y < hsv.rows; ++y) {
    const cv::Vec3b* row = hsv.ptr<cv::Vec3b>(y);
    uint8_t* o = out.ptr<uint8_t>(y);
    for (int x = 0; x < hsv.cols; ++x) {
      if (row[x][1] >= options.min_saturation && row[x][2] >= options.min_value) o[x] = lut[std::min(179, static_cast<int>(row[x][0]))];
    }
  }
  return out;
}

}  // namespace monosl::track
