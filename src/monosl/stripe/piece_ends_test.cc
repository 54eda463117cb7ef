// How far a stripe's light runs on past a piece's end: nowhere at the
// stripe's own end, over the stretch where the tracing lost a stripe whose
// light goes on, and "not known" for a piece too short to show its level.
#include <gtest/gtest.h>

#include <cmath>

#include "monosl/stripe/piece_ends.h"
#include "monosl/testing/synthetic_stripes.h"

namespace monosl::stripe {
namespace {

using testing::SyntheticLine;

// The line's centres from column `from` to `to` (the track a tracer would give).
std::vector<Centre> Track(const SyntheticLine& line, int from, int to) {
  std::vector<Centre> track;
  for (int x = from; x <= to; ++x) track.push_back({true, static_cast<double>(x), line.CentreAt(x), static_cast<float>(line.amplitude), 1.5f, false});
  return track;
}

class LightRunsOn : public ::testing::Test {
 protected:
  void SetUp() override {
    line_.y0 = 60.3;
    line_.slope = 0.02;
    line_.x_start = 40.0;
    line_.x_end = 260.0;
    line_.amplitude = 60;
    line_.sigma = 1.5;
    // Noise σ 4: contrast-to-noise 15, as a faint stripe on dark paint.
    image_ = testing::MakeSyntheticStripes(320, 120, {line_}, 20.0, 4.0, 11, CV_8U);
  }
  SyntheticLine line_;
  cv::Mat image_;
};

TEST_F(LightRunsOn, NotPastTheStripesOwnEnds) {
  std::vector<Centre> track = Track(line_, 42, 258);
  Eigen::Vector2d ends[2];
  float runs_on_px[2] = {-1, -1};
  LocateEnds(image_, line_.sigma, &track, ends, runs_on_px);
  EXPECT_NEAR(ends[0].x(), line_.x_start, 1.0);
  EXPECT_NEAR(ends[1].x(), line_.x_end, 1.0);
  EXPECT_LE(runs_on_px[0], 2.0f);
  EXPECT_LE(runs_on_px[1], 2.0f);
}

TEST_F(LightRunsOn, OverTheStretchTheTracingLost) {
  // The tracer lost the stripe after column 150 and before column 200 (a
  // strong edge of the scene, say); the light goes on to the stripe's ends.
  std::vector<Centre> left = Track(line_, 42, 150), right = Track(line_, 200, 258);
  Eigen::Vector2d ends[2];
  float left_on[2], right_on[2];
  LocateEnds(image_, line_.sigma, &left, ends, left_on);
  LocateEnds(image_, line_.sigma, &right, ends, right_on);
  EXPECT_LE(left_on[0], 2.0f);   // the stripe's own start
  EXPECT_LE(right_on[1], 2.0f);  // … and end
  // Past the lost ends, the light runs on to the stripe's ends 110 and 160 columns on.
  EXPECT_NEAR(left_on[1], line_.x_end - 150, 6.0);
  EXPECT_NEAR(right_on[0], 200 - line_.x_start, 6.0);
}

TEST_F(LightRunsOn, NotKnownForAPieceTooShortToShowItsLevel) {
  std::vector<Centre> track = Track(line_, 100, 110);
  Eigen::Vector2d ends[2];
  float runs_on_px[2];
  LocateEnds(image_, line_.sigma, &track, ends, runs_on_px);
  EXPECT_GE(runs_on_px[0], 200.0f);
  EXPECT_GE(runs_on_px[1], 200.0f);
}

}  // namespace
}  // namespace monosl::stripe
