#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <optional>
#include <vector>

#include "monosl/core/edge_points.h"
#include "monosl/core/sensor.h"

namespace monosl::slip {

// The laser line l5 on a flat face: a straight line in undistorted pixels.
struct LaserLine {
  ImageLine line;
  std::vector<Eigen::Vector2d> pixels;  // the stripe centres on it (image pixels)
};

// Extracts the stripe (Steger centres) and fits one line: seeded by the
// longest piece, then every piece's centres within a few pixels of it, so
// light on other surfaces does not pull it. Empty without a usable stripe.
std::optional<LaserLine> FindLaserLine(const cv::Mat& image, const Sensor& sensor);

}  // namespace monosl::slip
