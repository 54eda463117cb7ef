#pragma once

#include <Eigen/Core>
#include <array>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "monosl/core/edge_points.h"
#include "monosl/core/sensor.h"

namespace monosl::slip {

// The image features of the thesis's slip sensor (Fig. 4-4, 4-5): the
// rectangle's visible end edge l1, its two sides l2 and l4 (which run on
// out of view, or to the far edge l3), and the laser line l5 across them.
// Why a slip frame gives no pose: no rectangle, no laser line, the laser off
// the rectangle's sides, or lines that do not fit one rectangle.
enum class SlipStatus { kOk, kNoRectangle, kNoLaser, kLaserMissesRectangle, kInconsistent };

struct SlipFeatures {
  // kOk when the rectangle and the laser's crossings were found; until then, and on failure, why not.
  SlipStatus status = SlipStatus::kNoRectangle;
  std::string reason = "not searched yet";
  bool found() const { return status == SlipStatus::kOk; }
  ImageLine end_edge;                 // l1, undistorted pixels
  std::array<ImageLine, 2> sides;     // l2 (at P1), l4 (at P2); P1 → P2 runs so that the sides point "down" in a right-handed image frame
  ImageLine laser;                    // l5
  std::array<Eigen::Vector2d, 2> corners;   // P1, P2 in image pixels (distorted, for drawing)
  std::array<Eigen::Vector2d, 2> crossings; // P5 (l5 ∩ l2), P6 (l5 ∩ l4), image pixels
  bool whole_rectangle = false;       // all four edges in view (then l1 is the end nearer the laser)
  std::array<std::vector<Eigen::Vector2d>, 3> edge_points;  // l1, l2, l4, image pixels
  std::vector<Eigen::Vector2d> laser_points;                // image pixels
};

struct FeatureOptions {
  double blur_sigma_px = 1.0;       // Gaussian filter before the region search and the edges, 0…10
  double min_area_fraction = 0.01;  // smaller dark regions are not the rectangle (thesis: small-region removal), (0, 0.9)
  int laser_band_px = 7;            // half-height of the band about the laser line left out of edge sampling, 0…100
  void Check() const;               // throws monosl::Error naming the field and its range
};

// Finds l1, l2, l4 and l5 in one frame (8- or 16-bit, mono or colour).
// The rectangle may be seen at any tilt (its sides converge), with its
// hidden edge beyond any image border, on a grainy face or beside a darker
// background. Throws monosl::Error for an image that is not the sensor's
// size or type; a frame without the features is a result with a status and
// a reason naming the edge that failed and why.
SlipFeatures DetectSlipFeatures(const cv::Mat& image, const Sensor& sensor, const FeatureOptions& options = {});

}  // namespace monosl::slip
