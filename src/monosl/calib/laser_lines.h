#pragma once

#include <Eigen/Core>
#include <vector>

#include "monosl/core/camera.h"
#include "monosl/stripe/stripe_types.h"

namespace monosl::calib {

// One laser line on a flat target: the stripe pieces that lie on one
// straight line once the lens distortion is taken out.
struct LineGroup {
  std::vector<Eigen::Vector2d> pixels;  // image pixels (distorted), in stripe order
  double across = 0.0;                  // position across the stripes at the image centre (px), for ordering
};

// Groups a flat target's stripe pieces into laser lines (a dark mark or a
// chessboard's black squares break a line into pieces), ordered from the top
// of the image (the left for stripes down it). Groups with fewer than
// `min_points` points, or far fainter than the brightest line (the target's
// own bright parts, reflections), are dropped.
std::vector<LineGroup> GroupLaserLines(const stripe::StripeResult& stripes, const PinholeCamera& camera,
                                       int min_points = 40);

}  // namespace monosl::calib
