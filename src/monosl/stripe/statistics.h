#pragma once

#include <opencv2/core.hpp>

#include "monosl/stripe/stripe_types.h"

namespace monosl::stripe {

// Levels of a frame from a sparse sample (every few rows and columns).
struct FrameLevels {
  double background = 0;  // median
  double noise = 1;       // pixel noise σ, from neighbouring-pixel differences (ignores smooth structure)
  double peak = 0;        // a high percentile: the level of the stripes' cores
  double bright_level = 0;  // the level above which `bright_fraction` of the sample lies (thesis rule)
};

FrameLevels MeasureLevels(const cv::Mat& signal, const cv::Rect& region, double bright_fraction);

// The detection threshold (thesis 5.3.2, or the adaptive rule), at least one level above the background.
double ChooseThreshold(const FrameLevels& levels, const StripeOptions& options);

}  // namespace monosl::stripe
