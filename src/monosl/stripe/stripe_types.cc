#include "monosl/stripe/stripe_types.h"

#include <cmath>

#include "monosl/core/error.h"

namespace monosl::stripe {
namespace {

void Require(bool ok, const std::string& field, const std::string& range) {
  if (!ok) throw Error("stripe options: " + field + " must be " + range);
}

}  // namespace

const char* ToString(Estimator estimator) {
  switch (estimator) {
    case Estimator::kCentreOfMass:
      return "com";
    case Estimator::kGaussian3:
      return "gauss3";
    case Estimator::kSteger:
      return "steger";
  }
  return "?";
}

Estimator EstimatorFromString(const std::string& name) {
  if (name == "com" || name == "centre-of-mass") return Estimator::kCentreOfMass;
  if (name == "gauss3" || name == "gaussian") return Estimator::kGaussian3;
  if (name == "steger") return Estimator::kSteger;
  throw Error("unknown stripe estimator '" + name + "'; choose com, gauss3 or steger");
}


void StripeOptions::Check() const {
  Require(roi_window_fraction >= 0.1 && roi_window_fraction <= 1.0, "roi_window_fraction", "0.1…1");
  Require(bright_fraction >= 0.001 && bright_fraction <= 0.5, "bright_fraction", "0.001…0.5");
  Require(noise_factor >= 1.0 && noise_factor <= 50.0, "noise_factor", "1…50");
  Require(contrast_fraction >= 0.0 && contrast_fraction <= 0.9, "contrast_fraction", "0…0.9");
  Require(min_region_area_px >= 0.0, "min_region_area_px", "≥ 0");
  Require(stripe_sigma_px == 0.0 || (stripe_sigma_px >= 0.3 && stripe_sigma_px <= 20.0), "stripe_sigma_px",
          "0 (measure it) or 0.3…20 px");
  Require(max_dropout_px >= 0 && max_dropout_px <= 200, "max_dropout_px", "0…200");
  Require(max_jump_px >= 0.5 && max_jump_px <= 50.0, "max_jump_px", "0.5…50 px");
  Require(min_piece_length_px >= 2 && min_piece_length_px <= 10000, "min_piece_length_px", "2…10000");
  Require(polynomial_degree >= 0 && polynomial_degree <= 9, "polynomial_degree", "0 (off) … 9");
  Require(range_margin >= 0.0 && range_margin <= 2.0, "range_margin", "0…2");
  Require(alternative_margin >= range_margin && alternative_margin <= 10.0, "alternative_margin", "range_margin…10");
  Require(max_break_px >= 0 && max_break_px <= 1000, "max_break_px", "0…1000 px");
  Require(min_chain_length_px >= 0 && min_chain_length_px <= 100000, "min_chain_length_px", "0 (automatic) … 100000 px");
}

}  // namespace monosl::stripe
