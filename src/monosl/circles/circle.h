#pragma once

#include <Eigen/Core>

namespace monosl::circles {

// A circle in the image (pixels, OpenCV convention: pixel centres at integers).
struct Circle {
  Eigen::Vector2d centre{0, 0};
  double radius = 0.0;
  double score = 0.0;    // share of the rim the image supports with an edge (0…1), after refinement
  double longest_arc = 0.0;  // the longest unbroken supported stretch of the rim, as a share of it
  int support = 0;       // edge points the refinement used
  double axis_ratio = 1.0;   // minor over major axis of the ellipse that fits the rim's edge points best (1 = round)
  bool complete = false; // found as one closed contour (isoperimetric test) rather than from arcs
};

}  // namespace monosl::circles
