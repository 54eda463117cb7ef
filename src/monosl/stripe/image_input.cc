#include "monosl/stripe/image_input.h"

#include <opencv2/core.hpp>
#include <algorithm>
#include <string>
#include <vector>

#include "monosl/core/error.h"

namespace monosl::stripe {
namespace {

std::string Describe(const cv::Mat& m) {
  return std::to_string(m.cols) + "×" + std::to_string(m.rows) + ", " + std::to_string(m.channels()) + " channel(s), " +
         (m.depth() == CV_8U ? "8-bit" : m.depth() == CV_16U ? "16-bit" : "other depth");
}

// Stripe contrast of one channel on a sparse sample: a high percentile over the median.
double ChannelContrast(const cv::Mat& image, int channel) {
  std::vector<int> values;
  const int step = std::max(1, std::min(image.rows, image.cols) / 256);
  for (int y = 0; y < image.rows; y += step) {
    for (int x = 0; x < image.cols; x += 2) {
      values.push_back(image.depth() == CV_8U ? image.ptr<uint8_t>(y)[x * image.channels() + channel]
                                              : image.ptr<uint16_t>(y)[x * image.channels() + channel]);
    }
  }
  if (values.empty()) return 0.0;
  auto at = [&](double q) {
    const size_t k = static_cast<size_t>(q * (values.size() - 1));
    std::nth_element(values.begin(), values.begin() + k, values.end());
    return static_cast<double>(values[k]);
  };
  const double median = at(0.5), high = at(0.999);
  return high - median;
}

}  // namespace

PreparedImage PrepareImage(const cv::Mat& image, const cv::Mat& background, Channel channel, bool transpose) {
  if (image.empty()) throw Error("stripes: the image is empty");
  if (image.depth() != CV_8U && image.depth() != CV_16U) {
    throw Error("stripes: images must be 8- or 16-bit, got " + Describe(image));
  }
  if (image.channels() != 1 && image.channels() != 3 && image.channels() != 4) {
    throw Error("stripes: images must have 1, 3 or 4 channels, got " + Describe(image));
  }
  if (!background.empty() && (background.size() != image.size() || background.type() != image.type())) {
    throw Error("stripes: the laser-off image (" + Describe(background) + ") does not match the image (" + Describe(image) +
                "); both must come from the same camera settings");
  }
  PreparedImage out;
  out.max_value = image.depth() == CV_8U ? 255 : 65535;

  // Never written into: the caller's image stays as it was.
  cv::Mat laser = image;
  if (!background.empty()) {
    cv::Mat difference;
    cv::subtract(image, background, difference);  // saturates at 0
    laser = difference;
  }
  if (laser.channels() > 1) {
    int index;  // OpenCV order: B, G, R
    switch (channel) {
      case Channel::kRed: index = 2; break;
      case Channel::kGreen: index = 1; break;
      case Channel::kBlue: index = 0; break;
      case Channel::kMono: {
        cv::Mat grey;
        cv::Mat channels[4];
        cv::split(laser, channels);
        cv::addWeighted(channels[0], 1.0 / 3, channels[1], 1.0 / 3, 0.0, grey);
        cv::addWeighted(grey, 1.0, channels[2], 1.0 / 3, 0.0, grey);
        laser = grey;
        index = -1;
        break;
      }
      case Channel::kAuto:
      default: {
        index = 2;
        double best = -1.0;
        for (int c = 0; c < 3; ++c) {
          const double contrast = ChannelContrast(laser, c);
          if (contrast > best) {
            best = contrast;
            index = c;
          }
        }
      }
    }
    if (index >= 0) {
      cv::Mat single;
      cv::extractChannel(laser, single, index);
      laser = single;
    }
  }
  if (transpose) {
    cv::Mat t;
    cv::transpose(laser, t);
    laser = t;
  }
  out.signal = laser;
  out.transposed = transpose;
  return out;
}

}  // namespace monosl::stripe
