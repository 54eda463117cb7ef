#include "monosl/stripe/exposure_fusion.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "monosl/core/error.h"
#include "monosl/stripe/extractor.h"
#include "monosl/testing/synthetic_stripes.h"

namespace monosl::stripe {
namespace {

using testing::MakeSyntheticStripes;
using testing::SyntheticLine;

constexpr double kRatio = 4.0;

// Two lines of one view in long-exposure units: a bright one (600 over the
// background, which the long exposure clips) and a faint one (200).
std::vector<SyntheticLine> View(double scale) {
  std::vector<SyntheticLine> lines(2);
  lines[0].y0 = 80.3;
  lines[0].amplitude = 600 * scale;
  lines[1].y0 = 200.6;
  lines[1].amplitude = 200 * scale;
  for (SyntheticLine& l : lines) {
    l.slope = 0.021;
    l.x_start = 20;
    l.x_end = 620;
    l.sigma = 1.6;
  }
  return lines;
}

struct LineScore {
  double rms_px = 0;
  size_t points = 0, saturated = 0;
};

LineScore Score(const StripeResult& r, const SyntheticLine& line) {
  LineScore s;
  double sum2 = 0;
  for (const StripePiece& p : r.pieces) {
    for (const StripePoint& q : p.points) {
      const double off = q.pixel.y() - line.CentreAt(q.pixel.x());
      if (std::abs(off) > 3) continue;
      sum2 += off * off;
      ++s.points;
      s.saturated += q.saturated;
    }
  }
  s.rms_px = s.points ? std::sqrt(sum2 / s.points) : 1e9;
  return s;
}

// Each value comes from the long exposure where it does not clip, else from
// the short one times the ratio: the bright line, clipped in the long
// exposure, is whole in the fused frame, and the faint line has the long
// exposure's noise (a quarter of the short one's, in the view's units), so
// its centres are as precise as the long exposure's, not the short one's.
TEST(ExposureFusion, EachValueFromTheLongestExposureThatDoesNotClip) {
  const cv::Mat long_exposure = MakeSyntheticStripes(640, 300, View(1.0), 10.0, 2.0, 3, CV_8U);
  const cv::Mat short_exposure = MakeSyntheticStripes(640, 300, View(1.0 / kRatio), 10.0 / kRatio, 2.0, 4, CV_8U);
  const cv::Mat fused = FuseExposures(short_exposure, long_exposure, kRatio);
  ASSERT_EQ(fused.type(), CV_16UC1);
  int clipped_in_long = 0;
  for (int y = 0; y < fused.rows; ++y) {
    for (int x = 0; x < fused.cols; ++x) {
      const int l = long_exposure.at<uint8_t>(y, x), s = short_exposure.at<uint8_t>(y, x);
      const long expected = l < 255 ? std::lround(l * 257.0 / kRatio) : std::lround(s * 257.0);
      ASSERT_EQ(fused.at<uint16_t>(y, x), expected) << "at " << x << ", " << y;
      clipped_in_long += l == 255;
    }
  }
  ASSERT_GT(clipped_in_long, 1000) << "the long exposure clips the bright line";

  StripeOptions o;
  o.direction = StripeDirection::kAcross;
  const StripeExtractor extractor(o);
  const StripeResult from_fused = extractor.Extract(fused), from_long = extractor.Extract(long_exposure),
                     from_short = extractor.Extract(short_exposure);
  const std::vector<SyntheticLine> truth = View(1.0);
  const LineScore bright_fused = Score(from_fused, truth[0]), bright_long = Score(from_long, truth[0]);
  const LineScore faint_fused = Score(from_fused, truth[1]), faint_short = Score(from_short, truth[1]);
  EXPECT_GT(bright_fused.points, 550u);
  EXPECT_EQ(bright_fused.saturated, 0u);
  EXPECT_GT(bright_long.saturated, bright_long.points / 2) << "the long exposure alone clips the bright line";
  EXPECT_LT(bright_fused.rms_px, 0.05);
  EXPECT_GT(faint_fused.points, 550u);
  EXPECT_GT(faint_short.points, 550u);
  EXPECT_LT(faint_fused.rms_px, 0.5 * faint_short.rms_px) << "the faint line from the long exposure";
}

TEST(ExposureFusion, MismatchedFramesAndRatiosAreRefused) {
  const cv::Mat a(40, 60, CV_8UC1, cv::Scalar(10)), b(40, 62, CV_8UC1, cv::Scalar(10)), wide(40, 60, CV_16UC1, cv::Scalar(10));
  EXPECT_THROW(FuseExposures(a, b, 4.0), Error);
  EXPECT_THROW(FuseExposures(a, wide, 4.0), Error);
  EXPECT_THROW(FuseExposures(a, cv::Mat(), 4.0), Error);
  for (const double ratio : {1.0, 0.5, -2.0, std::nan("")}) EXPECT_THROW(FuseExposures(a, a, ratio), Error) << ratio;
  EXPECT_NO_THROW(FuseExposures(a, a, 1.5));
}

}  // namespace
}  // namespace monosl::stripe
