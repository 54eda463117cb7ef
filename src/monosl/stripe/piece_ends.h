#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <vector>

#include "monosl/stripe/centre.h"

namespace monosl::stripe {

// The sub-pixel ends of a stripe piece that runs along the image rows: at
// each end, where the stripe's light summed across it falls to half its level
// inside the piece, between column centres (a pixel-integrated edge crosses
// half at the edge). The end's row follows the piece's course there.
//
// A stripe that runs on over a surface's corner (down the side wall of a
// panel turned towards the camera) bends off its course there while its
// light goes on for a few pixels along the wall. Where the last centres fall
// away from the course, further and further at a steep angle, and the light
// on the course itself ends with them, the end is the corner and the
// centres beyond it are dropped from `points`.
void LocateEnds(const cv::Mat& signal, double sigma, std::vector<Centre>* points, Eigen::Vector2d ends[2]);

}  // namespace monosl::stripe
