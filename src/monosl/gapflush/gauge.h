#pragma once

#include <opencv2/core.hpp>
#include <map>
#include <memory>
#include <mutex>
#include <vector>

#include "monosl/core/bayer.h"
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
  // (not ok, or off the others) are discarded and the rest combined (thesis
  // abstract). `backgrounds` is empty or one per image.
  GapFlushResult Measure(const std::vector<cv::Mat>& images, const std::vector<cv::Mat>& backgrounds) const;

  // Combines measurements of one point: the largest set of ok ones that agree
  // within options.outlier_mm, averaged; inconsistent when fewer than half of
  // them agree (two that disagree say so rather than one being picked).
  GapFlushResult Combine(const std::vector<GapFlushResult>& results) const;

  // From stripes already extracted; `frame` (or empty) is the laser-on image
  // they came from, whose clipped pixels hide what lies under them.
  GapFlushResult MeasureStripes(const stripe::StripeResult& stripes, const cv::Mat& frame = cv::Mat()) const;

  const GapFlushOptions& options() const { return options_; }
  // Stripes that must agree on the joint: options.min_stripes, one with a one-line sensor.
  int StripesNeeded() const;

 private:
  const Sensor& sensor_;
  GapFlushOptions options_;
};

// One gauge per Bayer layout, made on first use: a camera's raw frames carry
// their layout, and the stripe extractor needs it. Safe to use from several
// threads; the sensor must outlive it.
class GaugesByBayer {
 public:
  GaugesByBayer(const Sensor& sensor, GapFlushOptions options);  // throws monosl::Error for invalid options
  const GapFlushGauge& For(BayerPattern bayer);

 private:
  const Sensor& sensor_;
  GapFlushOptions options_;
  std::mutex mutex_;
  std::map<BayerPattern, std::unique_ptr<GapFlushGauge>> gauges_;
};

}  // namespace monosl::gapflush
