#pragma once

// Step 4 of the laser-line decision (docs/line_identity.md): the geometry
// test. A wrong assignment of a group's ranks to planes maps a flat surface
// to a bent one; the alternatives that bend it well beyond the noise are
// ruled out.
#include <cstddef>
#include <vector>

#include "monosl/stripe/identity_linking.h"
#include "monosl/stripe/identity_shapes.h"

namespace monosl::stripe::identity {

// How far a group's stripes stray from one flat surface per cluster under an
// assignment (RMS, image px across the stripes); NaN when no cluster holds
// three ranks or more (two lines always fit a plane).
double Bend(const Context& c, const std::vector<Shape>& s, const Group& g, const std::vector<int>& plane_of_rank);

// Marks the alternatives geometry rules out: with the stripes on a flat
// surface (within the noise) under the best, those that bend it by a clear
// margin more. Sorts them, the live ones first, least bent first; returns how many live.
size_t RuleOutBent(const std::vector<Shape>& s, const Group& g, std::vector<IdentityAlternative>* alternatives);

}  // namespace monosl::stripe::identity
