#include "monosl/stripe/exposure_fusion.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "monosl/core/error.h"
#include "monosl/stripe/laser_signal.h"

namespace monosl::stripe {
namespace {

// Both exposures' values mapped through a table each (the long one's
// scaled down by the ratio), so the fusion is a look-up and a choice.
template <typename T>
void Fuse(const cv::Mat& short_exposure, const cv::Mat& long_exposure, double ratio, cv::Mat* fused) {
  const int top = short_exposure.depth() == CV_8U ? 255 : 65535;
  const double short_scale = 65535.0 / top, long_scale = short_scale / ratio;
  std::vector<uint16_t> from_short(top + 1), from_long(top + 1);
  for (int v = 0; v <= top; ++v) {
    from_short[v] = static_cast<uint16_t>(std::lround(std::min(v * short_scale, 65535.0)));
    from_long[v] = static_cast<uint16_t>(std::lround(v * long_scale));
  }
  const int values = short_exposure.cols * short_exposure.channels();
  for (int y = 0; y < short_exposure.rows; ++y) {
    const T* s = short_exposure.ptr<T>(y);
    const T* l = long_exposure.ptr<T>(y);
    uint16_t* out = fused->ptr<uint16_t>(y);
    for (int i = 0; i < values; ++i) out[i] = l[i] < top ? from_long[l[i]] : from_short[s[i]];
  }
}

}  // namespace

cv::Mat FuseExposures(const cv::Mat& short_exposure, const cv::Mat& long_exposure, double ratio) {
  if (short_exposure.empty() || long_exposure.empty()) throw Error("exposures: a frame of the pair is empty");
  if (short_exposure.size() != long_exposure.size() || short_exposure.type() != long_exposure.type()) {
    throw Error("exposures: the short exposure (" + DescribeFrame(short_exposure) + ") does not match the long one (" + DescribeFrame(long_exposure) +
                "); both must come from the same camera and view");
  }
  if (short_exposure.depth() != CV_8U && short_exposure.depth() != CV_16U) {
    throw Error("exposures: frames must be 8- or 16-bit, got " + DescribeFrame(short_exposure));
  }
  if (!std::isfinite(ratio) || ratio <= 1.0) {
    char given[32];
    std::snprintf(given, sizeof given, "%g", ratio);
    throw Error(std::string("exposures: the exposure ratio (long over short) must be above 1, got ") + given +
                "; give the long exposure's time over the short one's");
  }
  cv::Mat fused(short_exposure.size(), CV_MAKETYPE(CV_16U, short_exposure.channels()));
  if (short_exposure.depth() == CV_8U) Fuse<uint8_t>(short_exposure, long_exposure, ratio, &fused);
  else Fuse<uint16_t>(short_exposure, long_exposure, ratio, &fused);
  return fused;
}

}  // namespace monosl::stripe
