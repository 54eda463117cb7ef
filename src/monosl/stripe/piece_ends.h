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
void LocateEnds(const cv::Mat& signal, double sigma, const std::vector<Centre>& points, Eigen::Vector2d ends[2]);

}  // namespace monosl::stripe
