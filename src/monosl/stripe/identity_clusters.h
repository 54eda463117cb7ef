#pragma once

// Step 2 of the laser-line decision (docs/line_identity.md): chains that share
// columns form clusters; reflections and glints are left out; each cluster's
// chains are ranked by their order across the stripes.
#include <vector>

#include "monosl/stripe/identity_shapes.h"

namespace monosl::stripe::identity {

// Clusters of chains, reflections and glints left out, ranked across the stripes.
void RankClusters(std::vector<Shape>& s, double same_course_px, int planes);

}  // namespace monosl::stripe::identity
