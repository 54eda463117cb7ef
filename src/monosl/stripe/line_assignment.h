#pragma once

#include <string>
#include <vector>

#include "monosl/core/sensor.h"
#include "monosl/stripe/stripe_types.h"

namespace monosl::stripe {

struct AssignmentOutcome {
  bool ambiguous = false;
  std::string reason;
};

// Decides which laser plane each piece (image coordinates) belongs to. A
// plane is a candidate for a piece when the piece, triangulated with it,
// lies within the working range (with a margin): each plane and range
// predicts a band of the image where its line may appear. Then the order of
// the lines (thesis 5.3.2: sorted by y) binds pieces that share columns: the
// assignment that respects it and explains the most stripe light wins, so a
// reflection or glint that claims a plane over a true stripe's columns is
// left out. A piece whose plane differs between equally good assignments is
// ambiguous: it is left unassigned and the outcome says so.
AssignmentOutcome AssignPlanes(const Sensor& sensor, const StripeOptions& options, std::vector<StripePiece>* pieces);

}  // namespace monosl::stripe
