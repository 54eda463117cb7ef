#pragma once

#include <opencv2/core.hpp>
#include <vector>

#include "monosl/stripe/centre.h"
#include "monosl/stripe/laser_signal.h"
#include "monosl/stripe/stripe_types.h"

namespace monosl::stripe {

// Stripe pieces from linked centres, in work-image coordinates (stripes along
// the rows): tracks shorter than options.min_piece_length_px and pieces far
// wider than the others (blobs, glints) are dropped; each piece gets its
// sub-pixel ends, Steger's centres next to an end are trimmed (the filter
// straddles the end there), and with options.polynomial_degree it is smoothed
// by the thesis's polynomial. Pieces come out ordered across the stripes, then along.
std::vector<StripePiece> BuildPieces(const cv::Mat& signal, std::vector<std::vector<Centre>> tracks, double sigma,
                                     const StripeOptions& options);

// Carries pieces from work-image to image coordinates.
void PiecesToImage(const LaserSignal& signal, std::vector<StripePiece>* pieces);

}  // namespace monosl::stripe
