#pragma once

#include <opencv2/core.hpp>
#include <vector>

#include "monosl/stripe/stripe_types.h"

namespace monosl::stripe {

// What the chain search needs to know of the frame.
struct ChainContext {
  const cv::Mat& signal;  // the work image the pieces were found in
  double sigma_px = 1.5;  // the stripes' profile σ
  double noise = 1.0;     // pixel noise σ of the work image
};

// Joins the pieces of one stripe (work-image coordinates, stripes along the
// rows) into chains. Piece B continues piece A when it starts at most
// options.max_break_px after A ends (or overlaps it a little: a centre that
// jumped between two maxima), lies on A's course, and, across a break of
// more than two pixels, the light goes on along that course: a speckle
// dropout or a dark spot dims the stripe, while a gap, a step or an
// occlusion edge takes it away (or moves it off the course). Sets each
// piece's `chain`; chains list their pieces in order along the stripe.
std::vector<StripeChain> JoinPiecesIntoChains(const ChainContext& context, const StripeOptions& options,
                                              std::vector<StripePiece>* pieces);

// A chain that can be a laser stripe: at least `min_length_px` long, long
// and thin (a light spot or a glint is as wide as it is long), and smooth (the
// bright specks of noise or texture scatter about any course).
bool LooksLikeStripe(const StripeChain& chain, double min_length_px);

}  // namespace monosl::stripe
