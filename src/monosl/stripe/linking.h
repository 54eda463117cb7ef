#pragma once

#include <vector>

#include "monosl/stripe/centre.h"
#include "monosl/stripe/stripe_types.h"

namespace monosl::stripe {

// A centre found in one column, before linking.
struct Candidate {
  int column = 0;
  Centre centre;
};

// Links per-column centres (sorted by column) into stripe pieces: a centre
// joins the piece whose course (extrapolated from its last points) it
// continues within `max_jump_px`; a piece may skip up to `max_dropout_px`
// columns (a speckle dropout) and ends after a longer break. A centre that
// continues no piece starts a new one.
std::vector<std::vector<Centre>> LinkCentres(const std::vector<Candidate>& candidates, const StripeOptions& options);

}  // namespace monosl::stripe
