#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>

namespace monosl::track {

// A round target's outline in the image: a circle seen square-on, an
// ellipse when it is seen at a slant (a disc turned away by θ has an axis
// ratio of cos θ).
struct Ellipse {
  Eigen::Vector2d centre{0, 0};
  double major = 0.0, minor = 0.0;  // half-axes (px); `major` is the round object's radius
  double angle = 0.0;               // of the major axis from image x towards y (rad)
  double AxisRatio() const { return major > 0 ? minor / major : 1.0; }
  // Distance from the centre to the outline in the image direction `direction` (rad).
  double RadiusAt(double direction) const;
  // Whether a point lies inside the ellipse scaled by `scale`.
  bool Contains(const Eigen::Vector2d& p, double scale = 1.0) const;
  static Ellipse Circle(const Eigen::Vector2d& centre, double radius) { return {centre, radius, radius, 0.0}; }
};

struct RimFit {
  bool ok = false;
  Ellipse ellipse;
  double support = 0.0;  // share of the rays whose edge lies on the ellipse (0…1)
};

// The ellipse through a round target's rim. Along rays from `centre`, the
// edge where the target's colour gives way to something else — the
// strongest change of colour whose inside the `likelihood` map (CV_8U,
// 255 = the target's colour) calls the target and whose outside it does not
// — looked for between 0.45 and 1.5 times the `expected` outline's radius in
// that direction; then an ellipse through those edge points by RANSAC
// (OpenCV's direct least-squares fit on 5-point samples), so that edges of an
// occluder or a neighbour are left out. Without a likelihood map (empty),
// the strongest change of colour counts. `image` is the frame (CV_8UC3),
// `likelihood` the same size, or empty. Not ok when too few rays find an
// edge or no ellipse of about the expected size fits them.
RimFit FitRim(const cv::Mat& image, const cv::Mat& likelihood, const Eigen::Vector2d& centre, const Ellipse& expected);

}  // namespace monosl::track
