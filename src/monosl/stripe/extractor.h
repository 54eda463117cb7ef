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
  // Without a sensor there is no line assignment, and the stripe direction
  // is detected from the image unless `options.direction` is set.
  explicit StripeExtractor(StripeOptions options = {}, const Sensor* sensor = nullptr);

  // Throws monosl::Error for an unusable image (empty, wrong type, not the
  // sensor's size, a background that does not match). A frame without laser
  // light is a result with status kNoStripes.
  StripeResult Extract(const cv::Mat& image, const cv::Mat& background = cv::Mat()) const;

  const StripeOptions& options() const { return options_; }

 private:
  // The laser's light in the work image, and the stripes' direction (given, the sensor's, or detected).
  LaserSignal Prepare(const cv::Mat& image, const cv::Mat& background, StripeDirection* direction) const;

  StripeOptions options_;
  const Sensor* sensor_;
};

// Detects whether the bright structures of an image run across it or down it.
StripeDirection DetectStripeDirection(const cv::Mat& signal, double threshold);

}  // namespace monosl::stripe
