#pragma once

#include "monosl/core/sensor.h"
#include "monosl/stripe/stripe_types.h"

namespace monosl::stripe {

// Decides which laser line each chain of stripe pieces is (docs/line_identity.md).
//
// Chains shorter than options.min_chain_length_px, and chains far fainter
// than the others on their surface (reflections, glints), are not stripes.
// The rest are grouped: chains that share columns keep the lines' order
// across the image (thesis 5.3.2) and form a cluster, ranked by that order;
// clusters that continue each other across a joint are linked when the
// stripes' courses meet with one rank offset clearly better than the others.
// A group's assignments are the ways to map its ranks, in order, onto the
// laser planes (polynomial: C(planes, ranks) of them). An assignment is an
// alternative when it puts every chain within options.alternative_margin
// working ranges of the working range. One alternative decides the group;
// among several, geometry decides when the stripes lie on a flat surface
// under one and the others bend it well beyond the noise. Otherwise the
// group is undecided and its chains stay unassigned.
//
// Sets the pieces' plane, confidence and candidate planes, the chains'
// plane and group, and the result's groups.
void DecideLaserLines(const Sensor& sensor, const StripeOptions& options, StripeResult* result);

// The shortest chain that counts as a stripe (image px): options.min_chain_length_px,
// or 3 % of the image's extent along the stripes, at least options.min_piece_length_px.
double MinimumChainLength(int along_extent_px, const StripeOptions& options);

}  // namespace monosl::stripe
