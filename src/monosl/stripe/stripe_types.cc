#include "monosl/stripe/stripe_types.h"

#include <cmath>

#include "monosl/core/enum_names.h"
#include "monosl/core/error.h"
#include "monosl/core/option_check.h"

namespace monosl::stripe {
namespace {

constexpr std::initializer_list<EnumName<Estimator>> kEstimatorNames = {
    {Estimator::kCentreOfMass, "com"}, {Estimator::kGaussian3, "gauss3"}, {Estimator::kSteger, "steger"}};

}  // namespace

const char* ToString(Estimator estimator) { return NameOf(kEstimatorNames, estimator); }

Estimator EstimatorFromString(const std::string& name) {
  return ValueNamed(kEstimatorNames, "stripe estimator", name,
                    {{Estimator::kCentreOfMass, "centre-of-mass"}, {Estimator::kGaussian3, "gaussian"}});
}

void StripeOptions::Check() const {
  const OptionCheck check("stripe options");
  check.Range("roi_window_fraction", roi_window_fraction, 0.1, 1.0);
  check.Range("bright_fraction", bright_fraction, 0.001, 0.5);
  check.Range("noise_factor", noise_factor, 1, 50);
  check.Range("contrast_fraction", contrast_fraction, 0, 0.9);
  check.Range("min_region_area_px", min_region_area_px, 0, 1e12, "px²");
  check.Rule(stripe_sigma_px == 0.0 || (stripe_sigma_px >= 0.3 && stripe_sigma_px <= 20.0), "stripe_sigma_px", stripe_sigma_px,
             "0 (measure it) or 0.3…20 px");
  check.Range("max_dropout_px", max_dropout_px, 0, 200, "px");
  check.Range("max_jump_px", max_jump_px, 0.5, 50, "px");
  check.Range("min_piece_length_px", min_piece_length_px, 2, 10000, "px");
  check.Range("polynomial_degree", polynomial_degree, 0, 9);
  check.Range("range_margin", range_margin, 0, 2);
  check.Range("alternative_margin", alternative_margin, range_margin, 10);
  check.Range("max_break_px", max_break_px, 0, 1000, "px");
  check.Range("min_chain_length_px", min_chain_length_px, 0, 100000, "px (0: automatic)");
}

}  // namespace monosl::stripe
