#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

#include "monosl/core/sensor.h"
#include "monosl/stripe/stripe_types.h"

namespace monosl::surface {

struct CloudPoint {
  Eigen::Vector3d position{0, 0, 0};  // mm, laser frame (or the common frame after fusion)
  int plane = 0;                      // laser plane (stripe) index
  float intensity = 0;                // stripe peak above background
  int frame = 0;                      // which image it came from
};

// Every stripe point with a laser plane, triangulated into the laser frame
// (thesis eq. 6-2 … 6-6). Grazing intersections (ray within `min_angle_deg`
// of its plane) are left out.
std::vector<CloudPoint> StripeCloud(const Sensor& sensor, const stripe::StripeResult& stripes, int frame = 0,
                                    double min_angle_deg = 2.0);

// Points of one frame carried into a common frame by that frame's
// world_from_laser pose, appended to `fused`.
void AddToCloud(const std::vector<CloudPoint>& frame_points, const Eigen::Isometry3d& world_from_laser,
                std::vector<CloudPoint>* fused);

}  // namespace monosl::surface
