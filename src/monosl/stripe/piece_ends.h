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
//
// `runs_on_px`, when given, gets per end how far (px along the stripe) its
// light runs on past the last centre along the piece's course at half its
// level inside the piece or more (the median over a few columns, against
// speckle). A sharp edge's light ends within a pixel or two; a rounded
// edge's goes on over the rounding; where the tracing lost the stripe (a
// strong edge or a stray light of the scene crossed it, or it grew faint
// for a stretch) it goes on over the surface.
void LocateEnds(const cv::Mat& signal, double sigma, std::vector<Centre>* points, Eigen::Vector2d ends[2], float runs_on_px[2] = nullptr);

}  // namespace monosl::stripe
