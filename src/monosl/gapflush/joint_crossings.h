#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "monosl/core/sensor.h"
#include "monosl/gapflush/gapflush_types.h"
#include "monosl/stripe/stripe_types.h"

namespace monosl::gapflush {

struct ProfilePoint {
  Eigen::Vector3d laser{0, 0, 0};  // triangulated, laser frame (mm)
  Eigen::Vector2d pixel{0, 0};
  bool saturated = false;
};

// A panel as one laser stripe crosses it: its triangulated profile, ordered
// away from the joint or towards it as along the stripe, and the sub-pixel
// image end of the stripe at the joint.
struct PanelProfile {
  std::vector<ProfilePoint> points;  // in stripe order (increasing laser X)
  Eigen::Vector2d joint_end_px{0, 0};
};

// Where one laser stripe crosses the joint: the reference and measured panels.
struct JointCrossing {
  int plane = 0;
  PanelProfile reference, measured;
};

// Finds the joint on every laser stripe. Pieces of one plane that continue
// each other (a dropout, a glint, or a break the stripe's light runs over
// from both sides) are merged into runs; runs at least
// `min_panel_length_mm` long are panels, except a run lying more than 1 mm
// deeper than the panels on both sides of it (the floor seen through the
// gap). The joint is a break between two panels where the stripe's light
// ends on both sides (not one where it runs on past a piece's end: there the
// tracing lost the stripe, the panel goes on); with three stripes or more,
// the breaks that lie on one straight line across the most stripes, and a
// stripe whose breaks all lie off it gives no crossing. What lies in the
// break (floor, side walls) is left out. A break that runs mostly over
// pixels clipped in `frame` (the laser-on image the stripes came from;
// empty: none known) is hidden, not seen: a lamp mirrored in glossy paint, a
// saturating glint. It is bridged like a dropout, so it is never taken for
// the joint. A pixel is clipped at the frame's top value in any channel: 255
// in 8 bits, a 16-bit frame's own maximum (4095 or 65535 as the camera has
// it). `reason` says why nothing was found.
std::vector<JointCrossing> FindJointCrossings(const Sensor& sensor, const stripe::StripeResult& stripes,
                                              const GapFlushOptions& options, const cv::Mat& frame, std::string* reason);

}  // namespace monosl::gapflush
