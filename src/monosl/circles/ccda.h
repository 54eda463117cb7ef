#pragma once

#include <opencv2/core.hpp>
#include <vector>

#include "monosl/circles/circle.h"

namespace monosl::circles {

struct CircleOptions {
  double min_radius_px = 5.0;
  double max_radius_px = 0.0;        // 0 = half the image's shorter side
  double blur_sigma_px = 1.0;        // Gaussian filter before the edges
  double canny_low = 25.0;           // Canny hysteresis thresholds on the Sobel magnitude (8-bit scale)
  double canny_high = 60.0;
  // Isoperimetric quotient 4πS/P² above which a closed contour is a whole
  // circle. A pixel contour's perimeter runs long, so a digital circle scores
  // about 0.85–0.9, not 1; this threshold is calibrated on rendered circles.
  double complete_quotient = 0.8;
  double corner_epsilon_px = 1.5;    // Douglas–Peucker tolerance for the high-curvature points
  double max_arc_turn_deg = 75.0;    // a sharper turn between two segments ends an arc
  int min_arc_points = 12;           // shorter contour pieces are noise
  double max_arc_rms_px = 1.0;       // an arc farther than this (or 4 % of its radius) from its circle is not circular
  double min_candidate_support = 0.4;  // eq. 3-18 on the edge map, before refinement
  double min_score = 0.4;            // share of the rim with a sub-pixel edge on the refined circle
  // … and the longest unbroken stretch of it: a partly hidden circle keeps
  // its rim in one or two long arcs, a circle that merely grazes an ellipse
  // or meets clutter edges here and there does not.
  double min_arc_share = 0.25;
  // Minor over major axis of the ellipse through the refined rim's edge
  // points below which it is an ellipse, not a circle. Rendered circles
  // measure 0.97–1 even with blur, noise and JPEG; round objects in
  // photographs, seen a little from the side, 0.91–0.98 (OpenCV's stuff.jpg).
  // Every circle reports its own axis_ratio; raise this to keep only those
  // seen square-on.
  double min_axis_ratio = 0.9;
  bool refine = true;                // sub-pixel centre and radius from radial edge profiles
  // Look for candidates in a half-size copy: a third faster, but circles
  // under ~12 px radius that are partly hidden or noisy are missed more often.
  bool half_size_candidates = false;
  void Check() const;                // throws monosl::Error naming the field
};

// The thesis's contour-based circle detector (CCDA, Algorithms 1–2):
// contours of the edge map; whole circles by the isoperimetric quotient;
// the other contours cut at their high-curvature points into arcs, each
// arc's circle checked against the edge map (midpoint circle, eq. 3-17,
// 3-18); duplicates merged; centre and radius refined by least squares on
// sub-pixel edge points found along radial profiles.
class CircleDetector {
 public:
  explicit CircleDetector(CircleOptions options = {});  // throws monosl::Error for bad options
  // Circles in the image (8- or 16-bit, mono or BGR), best score first; in
  // `roi` only, when it is given (coordinates stay the image's).
  std::vector<Circle> Detect(const cv::Mat& image, cv::Rect roi = cv::Rect()) const;
  const CircleOptions& options() const { return options_; }

 private:
  CircleOptions options_;
};

}  // namespace monosl::circles
