#include "monosl/stripe/centre.h"

#include <gtest/gtest.h>

#include <cmath>

namespace monosl::stripe {
namespace {

// One column holding a Gaussian stripe profile of σ `sigma` about row
// `centre`, `amplitude` over a background of 10, clipped at 255 as a camera
// clips it.
cv::Mat ClippedProfile(double centre, double sigma, double amplitude) {
  cv::Mat column(64, 1, CV_8UC1);
  for (int y = 0; y < column.rows; ++y) {
    const double v = 10.0 + amplitude * std::exp(-0.5 * (y - centre) * (y - centre) / (sigma * sigma));
    column.at<uint8_t>(y, 0) = static_cast<uint8_t>(std::min(255.0, std::round(v)));
  }
  return column;
}

// A clipped core's centre comes from its unclipped flanks: at any sub-pixel
// phase and however far the core is clipped, it is the profile's true
// centre, and the centre says it is saturated.
TEST(CentreEstimator, ClippedCoreCentreFromItsFlanks) {
  for (const Estimator kind : {Estimator::kSteger, Estimator::kCentreOfMass, Estimator::kGaussian3}) {
    const CentreEstimator estimator(kind, 1.5, 255);
    for (const double amplitude : {200.0, 600.0, 2000.0}) {
      for (const double phase : {0.0, 0.2, 0.45, 0.7}) {
        const double truth = 30.0 + phase;
        const cv::Mat column = ClippedProfile(truth, 1.5, amplitude);
        const Centre c = estimator.Estimate(column, 0, 28, 33);
        SCOPED_TRACE("estimator " + std::to_string(static_cast<int>(kind)) + ", amplitude " + std::to_string(amplitude) + ", phase " +
                     std::to_string(phase));
        ASSERT_TRUE(c.ok);
        EXPECT_NEAR(c.y, truth, 0.05);
        EXPECT_EQ(c.saturated, amplitude + 10.0 > 255.0);
      }
    }
  }
}

}  // namespace
}  // namespace monosl::stripe
