#pragma once

#include <opencv2/core.hpp>
#include <vector>

#include "monosl/core/sensor.h"
#include "monosl/gapflush/gapflush_types.h"

namespace monosl::gapflush {

// The gap & flush gauge (thesis chapter 5; definitions in docs/gapflush.md):
// stripes → triangulated panel profiles → the joint on each stripe → edge
// points → reference and measured surfaces → gap and flush per stripe →
// totals (thesis eq. 5-10, 5-11) over the stripes that agree, a status and a
// verdict.
class GapFlushGauge {
 public:
  // Throws monosl::Error for invalid options.
  GapFlushGauge(const Sensor& sensor, GapFlushOptions options);

  // One image (and optionally its laser-off image). Throws monosl::Error for
  // an unusable image; a measurement that cannot be trusted is a status.
  GapFlushResult Measure(const cv::Mat& image, const cv::Mat& background = cv::Mat()) const;

  // Several images of one point: each is measured, the non-conforming ones
  // (not ok, or off the others' median) are discarded and the rest combined
  // (thesis abstract). `backgrounds` is empty or one per image.
  GapFlushResult Measure(const std::vector<cv::Mat>& images, const std::vector<cv::Mat>& backgrounds) const;

  // From stripes already extracted.
  GapFlushResult MeasureStripes(const stripe::StripeResult& stripes) const;

  const GapFlushOptions& options() const { return options_; }

 private:
  const Sensor& sensor_;
  GapFlushOptions options_;
};

}  // namespace monosl::gapflush
