#pragma once

// The order across the stripes within each cluster (docs/line_identity.md, step 2).
#include <vector>

#include "monosl/stripe/identity_shapes.h"

namespace monosl::stripe::identity {

// Ranks every cluster's chains by the order across the stripes (the longest
// chain of "above" relations); a cycle (crossing chains) drops its faintest chain.
// A chain ranked from the top of its cluster may rank differently from the
// bottom: a stripe broken in two, one half with no stripe above it in its
// columns. Such a chain takes the rank of a chain of the cluster whose course
// it continues, or else is deferred: left out of the decision and placed
// between its decided neighbours afterwards.
void Rank(std::vector<Shape>& s, double same_course_px);

}  // namespace monosl::stripe::identity
