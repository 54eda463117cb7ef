#pragma once

#include <opencv2/core.hpp>

#include "monosl/core/sensor.h"
#include "monosl/stripe/laser_signal.h"
#include "monosl/stripe/stripe_types.h"

namespace monosl::stripe {

// Laser stripe extraction (thesis 2.3.2, 5.3.1, 5.3.2, 6.2): the laser's
// light (its colour, minus the laser-off image) → ROI by the moving search
// window → adaptive threshold and removal of small regions → sub-pixel
// centre per column (or per row for stripes down the image) → pieces with
// sub-pixel ends → optional polynomial smoothing → chains of pieces across
// short breaks → which laser line each chain is (with a sensor).
class StripeExtractor {
 public:
  // Without a sensor there is no line assignment, and unless
  // `options.direction` is set the stripes are looked for both ways and the
  // way with the longer stripes is kept.
  explicit StripeExtractor(StripeOptions options = {}, const Sensor* sensor = nullptr);

  // Throws monosl::Error for an unusable image (empty, wrong type, not the
  // sensor's size, a background that does not match). A frame without laser
  // light is a result with status kNoStripes.
  StripeResult Extract(const cv::Mat& image, const cv::Mat& background = cv::Mat()) const;

  const StripeOptions& options() const { return options_; }

 private:
  // The extraction with the stripes running one way.
  StripeResult ExtractAlong(const cv::Mat& image, const cv::Mat& background, LaserColour colour, StripeDirection direction) const;

  StripeOptions options_;
  const Sensor* sensor_;
};

}  // namespace monosl::stripe
