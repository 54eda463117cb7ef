#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "monosl/core/laser_fan.h"

namespace monosl::stripe {

// Which image channel carries the laser.
enum class Channel { kAuto, kMono, kRed, kGreen, kBlue };
// Sub-pixel centre estimators across the stripe.
enum class Estimator {
  kCentreOfMass,  // thesis 5.3.2: intensity centroid of the profile
  kGaussian3,     // three-point Gaussian fit at the profile's maximum
  kSteger,        // Steger 1998: Gaussian-derivative (Hessian) line point
};
// How the detection threshold is chosen.
enum class ThresholdRule {
  kAdaptive,  // background + max(k·noise, fraction of the peak contrast)
  kThesis,    // thesis 5.3.2 step 3: the brightest `bright_fraction` of the ROI pass
};

const char* ToString(Estimator estimator);
Estimator EstimatorFromString(const std::string& name);  // throws monosl::Error
Channel ChannelFromString(const std::string& name);      // throws monosl::Error

struct StripeOptions {
  Channel channel = Channel::kAuto;  // auto: mono images as they are, colour: the channel with most stripe contrast
  Estimator estimator = Estimator::kSteger;
  // Stripe direction; unset = from the sensor, or detected from the image.
  std::optional<StripeDirection> direction;

  // Region of interest by the thesis's moving search window (eq. 5-1, 5-2).
  bool use_roi = true;
  double roi_window_fraction = 0.5;  // initial window size as a fraction of the image side, 0.1…1

  ThresholdRule threshold_rule = ThresholdRule::kAdaptive;
  double bright_fraction = 0.07;   // kThesis: share of ROI pixels above the threshold, 0.001…0.5
  double noise_factor = 5.0;       // kAdaptive: threshold at least this many noise σ above background, 1…50
  double contrast_fraction = 0.2;  // kAdaptive: … and this share of the stripe contrast, 0…0.9
  double min_region_area_px = 12;  // κ of thesis eq. 5-3: smaller regions are noise, ≥ 0

  double stripe_sigma_px = 0.0;    // expected Gaussian σ of the stripe profile; 0 = measured from the image
  int max_dropout_px = 8;          // a break of at most this many columns (a speckle dropout) is joined, 0…200
  double max_jump_px = 2.5;        // a centre this far off the stripe's course starts a new piece, 0.5…50
  int min_piece_length_px = 12;    // shorter pieces are dropped, 2…10000
  int polynomial_degree = 0;       // thesis smoothing: fit each piece by a polynomial of this degree; 0 = off, ≤ 9

  // Line assignment (with a sensor): how far beyond the working range a
  // stripe may lie and still belong to a plane, as a fraction of the range.
  double range_margin = 0.15;

  void Check() const;  // throws monosl::Error naming the field and its allowed range
};

// A sub-pixel point on a stripe's centre line.
struct StripePoint {
  Eigen::Vector2d pixel{0, 0};  // image pixels, OpenCV convention
  float intensity = 0;          // peak height above the local background (image units)
  float width = 0;              // Gaussian σ of the profile across the stripe (px)
  bool saturated = false;       // the profile reached the image's maximum value
};

// An unbroken piece of a stripe.
struct StripePiece {
  std::vector<StripePoint> points;  // ordered along the stripe (increasing x, or y for stripes down the image)
  Eigen::Vector2d ends[2] = {{0, 0}, {0, 0}};  // sub-pixel ends along the stripe: where its light falls to half
  int plane = -1;                   // laser plane index, or -1 when unassigned or ambiguous
  double confidence = 0.0;          // 0…1 that `plane` is right
  std::vector<int> candidate_planes;  // planes whose working-range band holds this piece
  double mean_intensity = 0.0;
  double mean_width = 0.0;
  double saturated_fraction = 0.0;
};

// What a frame's stripes allow: lines known, no laser light, or lines that
// more than one assignment explains.
enum class StripeStatus { kOk, kNoStripes, kAmbiguous };

struct StripeResult {
  StripeStatus status = StripeStatus::kOk;
  std::string reason;
  std::vector<StripePiece> pieces;
  StripeDirection direction = StripeDirection::kAcross;
  cv::Rect roi;
  double background = 0, noise = 0, threshold = 0, stripe_sigma_px = 0;
  double milliseconds = 0;
};

}  // namespace monosl::stripe
