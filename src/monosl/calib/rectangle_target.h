#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "monosl/core/camera.h"
#include "monosl/core/plane.h"

namespace monosl::calib {

// How the rectangle's vertices are located.
enum class VertexMethod {
  kEdges,   // sub-pixel edge points along each side, a straight line per side (undistorted), sides intersected
  kHarris,  // the thesis's way (2.3.1): corner refinement at each vertex (cornerSubPix on the Harris response)
};

struct RectangleDetection {
  bool found = false;
  std::string reason;
  std::array<Eigen::Vector2d, 4> vertices;           // image pixels, around the rectangle
  std::array<std::vector<Eigen::Vector2d>, 4> edges;  // sub-pixel edge points of side k (vertex k → k+1), image pixels
  double contrast = 0;                               // light minus dark level
};

// Finds a known-size dark rectangle on a light plane (thesis 2.3.1): the
// darkest large four-sided region that does not touch the image border.
RectangleDetection DetectRectangle(const cv::Mat& image, const PinholeCamera& camera, VertexMethod method = VertexMethod::kEdges);

struct RectanglePose {
  bool ok = false;
  std::string reason;
  Eigen::Isometry3d camera_from_target = Eigen::Isometry3d::Identity();  // target: origin at a vertex, X along the width, Z away from the camera
  Plane plane;           // the target plane in the camera frame
  double rms_px = 0.0;   // edge points' distance from the fitted rectangle's sides
};

// The target's pose from the detection: IPPE on the four vertices (both
// ways of laying the width along the sides tried), then least squares on
// every edge point's distance from the projected sides (Ceres). Replaces
// the thesis's eq. 2-34, a linear fit that ignores the rotation constraint.
RectanglePose EstimateRectanglePose(const RectangleDetection& detection, const PinholeCamera& camera, double width_mm,
                                    double height_mm);

// True if the target stayed put between a laser-on and a laser-off image:
// the laser-on image matches the laser-off one along the rectangle's edges.
bool SameTargetPosition(const cv::Mat& laser_on, const cv::Mat& laser_off, const RectangleDetection& detection);

}  // namespace monosl::calib
