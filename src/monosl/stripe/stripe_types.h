#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "monosl/core/bayer.h"
#include "monosl/core/laser_colour.h"
#include "monosl/core/laser_fan.h"

namespace monosl::stripe {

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

// What the background given with a frame is.
enum class BackgroundKind {
  kLaserOffFrame,  // a camera frame of the same view without the laser: as noisy as the frame, subtracted
                   // quietened and on a pedestal so that the difference keeps its noise whole
  kModel,          // the scene without the laser made from the frame itself (say, an opening across the
                   // stripes): noise-free and nowhere above the frame, subtracted as it is, the
                   // difference one-sided like one clipped at 0
};

const char* ToString(Estimator estimator);
Estimator EstimatorFromString(const std::string& name);  // throws monosl::Error

struct StripeOptions {
  // The laser's colour in colour and Bayer images; unset: the sensor's, else
  // detected from the frame. Mono images are used as they are.
  std::optional<LaserColour> laser_colour;
  BayerPattern bayer = BayerPattern::kNone;  // a raw single-channel frame with this colour filter layout
  BackgroundKind background = BackgroundKind::kLaserOffFrame;  // what Extract's background is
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

  // Chains: pieces of one stripe joined across breaks of at most this many
  // pixels where the light goes on along the stripe's course (speckle, dark
  // spots), never across a gap, a step or an occlusion, 0…1000.
  int max_break_px = 60;
  // Chains shorter than this are not stripes (noise, texture, glints); 0 = 3 %
  // of the image along the stripes, at least min_piece_length_px.
  int min_chain_length_px = 0;

  // Line identity (with a sensor). A plane is a candidate of a piece when the
  // piece lies within the working range widened by `range_margin` of its
  // width. Assignments that put the stripes up to `alternative_margin` range
  // widths beyond the range are alternatives too: a frame that fits one in
  // range and one beyond is ambiguous unless geometry rules one out.
  double range_margin = 0.15;
  double alternative_margin = 2.0;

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
  // Per end: how far (px) the stripe's light runs on past it along its course at half its level or
  // more: a pixel or two at a sharp edge, the rounding at a rounded one, further where the tracing lost
  // the stripe (a strong edge or a stray light of the scene crossed it, a faint stretch). A piece too
  // short to show its own level gets 256 (not known).
  float light_runs_on_px[2] = {0, 0};
  int plane = -1;                   // laser plane index, or -1 when unassigned or ambiguous
  double confidence = 0.0;          // 0…1 that `plane` is right
  int chain = -1;                   // the chain it belongs to (StripeResult::chains)
  std::vector<int> candidate_planes;  // planes whose working-range band holds this piece
  double mean_intensity = 0.0;
  double mean_width = 0.0;
  double saturated_fraction = 0.0;
};

// What a frame's stripes allow: lines known, no laser light, or lines that
// more than one assignment explains.
enum class StripeStatus { kOk, kNoStripes, kAmbiguous };

// The pieces of one stripe on one surface, joined across short breaks.
struct StripeChain {
  std::vector<int> pieces;  // indices into StripeResult::pieces, along the stripe
  int plane = -1;           // decided laser plane, or -1
  int group = -1;           // the identity group it was decided in (StripeResult::groups), -1: not a stripe
  double length_px = 0.0;   // extent along the stripes
  double mean_intensity = 0.0;
  double width_px = 0.0;    // mean Gaussian σ of its profile
  double scatter_px = 0.0;  // how far its centres wander about their local course (RMS)
};

// How the laser lines of a group of chains were decided (stripes that share
// a surface or continue each other across a joint are decided together).
enum class IdentityBasis {
  kAllLinesInView,  // as many stripes as laser lines: their order decides
  kWorkingRange,    // one assignment alone keeps every stripe near the working range
  kGeometry,        // the others bend a flat surface (docs/line_identity.md)
  kUndecided,       // more than one assignment fits: ambiguous
};

// One assignment of laser lines that fits a group's stripes.
struct IdentityAlternative {
  std::vector<int> planes;  // per chain of the group, in group order
  int first_plane = 0, last_plane = 0;
  double depth_mm = 0.0;    // median distance along laser Z it implies
  bool in_range = true;     // that distance within the working range
  double bend_px = 0.0;     // how far the stripes stray from one flat surface under it (RMS, px); NaN: not measurable
  bool ruled_out = false;   // geometry rules it out: it bends the surface well beyond the least bent one
};

struct IdentityGroup {
  std::vector<int> chains;  // indices into StripeResult::chains
  IdentityBasis basis = IdentityBasis::kUndecided;
  std::vector<IdentityAlternative> alternatives;  // the decided one (or the live ones) first, then those ruled out
  int points = 0;           // stripe points in its chains
  std::string description;  // e.g. "lines 1–4 at 268 mm or lines 0–3 at 300 mm (beyond the working range)"
};

struct StripeResult {
  StripeStatus status = StripeStatus::kOk;
  std::string reason;
  std::vector<StripePiece> pieces;
  std::vector<StripeChain> chains;
  std::vector<IdentityGroup> groups;
  LaserColour laser_colour = LaserColour::kWhite;  // the colour whose light was measured (colour and Bayer frames)
  StripeDirection direction = StripeDirection::kAcross;
  cv::Rect roi;
  double background = 0, noise = 0, threshold = 0, stripe_sigma_px = 0;
  double saturated_fraction = 0;  // share of all stripe points whose core is clipped (their centres come from the flanks)
  double milliseconds = 0;
};

}  // namespace monosl::stripe
