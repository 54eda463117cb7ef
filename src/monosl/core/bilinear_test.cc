#include "monosl/core/bilinear.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>

namespace monosl {
namespace {

// A plane's values, 3 + 2x + 5y (and per channel c: + 40c), are reproduced
// exactly between pixels: bilinear interpolation is exact on planes.
TEST(Bilinear, ReproducesAPlaneInEveryChannel) {
  cv::Mat bytes(6, 7, CV_8UC3), floats(6, 7, CV_32FC1);
  for (int y = 0; y < bytes.rows; ++y) {
    for (int x = 0; x < bytes.cols; ++x) {
      for (int c = 0; c < 3; ++c) bytes.at<cv::Vec3b>(y, x)[c] = static_cast<uint8_t>(3 + 2 * x + 5 * y + 40 * c);
      floats.at<float>(y, x) = static_cast<float>(0.5 * x - 0.25 * y);
    }
  }
  for (const auto& [x, y] : {std::pair{0.0, 0.0}, std::pair{2.25, 3.5}, std::pair{5.9, 4.99}}) {
    float out[3];
    SampleChannels<uint8_t, 3>(bytes, x, y, out);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(out[c], 3 + 2 * x + 5 * y + 40 * c, 1e-4) << x << "," << y << " channel " << c;
    float one;
    SampleChannels<float, 1>(floats, x, y, &one);
    EXPECT_NEAR(one, 0.5 * x - 0.25 * y, 1e-6);
    EXPECT_NEAR(SampleBilinear(floats, x, y), 0.5 * x - 0.25 * y, 1e-6);
  }
}

TEST(Bilinear, IsNotANumberOutsideTheImage) {
  const cv::Mat floats(4, 4, CV_32FC1, cv::Scalar(1));
  EXPECT_TRUE(std::isnan(SampleBilinear(floats, -0.1, 1)));
  EXPECT_TRUE(std::isnan(SampleBilinear(floats, 1, 3.0)));  // the last row has no row below to blend with
  EXPECT_DOUBLE_EQ(SampleBilinear(floats, 2.999, 2.999), 1.0);
}

}  // namespace
}  // namespace monosl
