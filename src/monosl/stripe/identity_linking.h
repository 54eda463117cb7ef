#pragma once

// Step 2, continued (docs/line_identity.md): clusters that follow each other
// along the stripes (the panels either side of a joint) are linked when one
// rank offset makes their courses meet, and linked clusters form a group.
#include <vector>

#include "monosl/stripe/identity_shapes.h"

namespace monosl::stripe::identity {

// Linked clusters, decided together.
struct Group {
  std::vector<int> shapes;  // indices into the shapes
  std::vector<int> rank;    // per shape: rank within the group
  int ranks = 0;
};

// Groups of clusters joined by links, each shape with its rank in the group.
std::vector<Group> GroupClusters(std::vector<Shape>& s, const Context& c);

}  // namespace monosl::stripe::identity
