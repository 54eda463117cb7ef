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

namespace {

// A hue's vote shared between the two bins whose centres lie either side of
// it, in proportion to its nearness (the hue circle wraps): the histogram
// then changes smoothly as a hue drifts, rather than all at once as it
// crosses a bin's edge.
struct SharedVote {
  int lower = 0, upper = 0;
  double upper_share = 0.0;
};

SharedVote VoteOf(int hue, int bins) {
  const double t = (hue + 0.5) * bins / 180.0 - 0.5;  // in bin centres
  const double lower = std::floor(t);
  SharedVote v;
  v.lower = (static_cast<int>(lower) + bins) % bins;
  v.upper = (v.lower + 1) % bins;
  v.upper_share = t - lower;
  return v;
}

}  // namespace

HueHistogram HueHistogram::FromHsv(const cv::Mat& hsv, const cv::Mat& mask, const HueOptions& options) {
  HueHistogram h(options.bins);
  SharedVote votes[180];
  for (int hue = 0; hue < 180; ++hue) votes[hue] = VoteOf(hue, options.bins);
  double total = 0;
  for (int y = 0; y < hsv.rows; ++y) {
    const cv::Vec3b* row = hsv.ptr<cv::Vec3b>(y);
    const uint8_t* m = mask.empty() ? nullptr : mask.ptr<uint8_t>(y);
    for (int x = 0; x < hsv.cols; ++x) {
      if (m && !m[x]) continue;
      total += 1.0;
      if (row[x][1] < options.min_saturation || row[x][2] < options.min_value) {
        h.p_[options.bins] += 1.0;
        continue;
      }
      const SharedVote& v = votes[std::min(179, static_cast<int>(row[x][0]))];
      h.p_[v.lower] += 1.0 - v.upper_share;
      h.p_[v.upper] += v.upper_share;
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

double HueHistogram::HueBhattacharyya(const HueHistogram& other) const {
  if (p_.size() != other.p_.size() || p_.empty()) return 0.0;
  const double mine = 1.0 - p_.back(), theirs = 1.0 - other.p_.back();
  if (mine <= 0 || theirs <= 0) return 0.0;
  double rho = 0;
  for (size_t u = 0; u + 1 < p_.size(); ++u) rho += std::sqrt(p_[u] * other.p_[u]);
  return std::min(1.0, rho / std::sqrt(mine * theirs));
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
  if (p_.empty()) return out;
  // Each hue's likelihood read between the two bins it votes for, 255 for the likeliest hue.
  double likelihood[180], peak = 0;
  for (int h = 0; h < 180; ++h) {
    const SharedVote v = VoteOf(h, options.bins);
    likelihood[h] = (1.0 - v.upper_share) * p_[v.lower] + v.upper_share * p_[v.upper];
    peak = std::max(peak, likelihood[h]);
  }
  if (peak <= 0) return out;
  uint8_t lut[180];
  for (int h = 0; h < 180; ++h) lut[h] = static_cast<uint8_t>(std::lround(255.0 * likelihood[h] / peak));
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
