#pragma once

#include <Eigen/Core>
#include <vector>

#include "monosl/core/sensor.h"
#include "monosl/sim/scene.h"

namespace monosl::sim {

struct TruthPoint {
  Eigen::Vector3d world{0, 0, 0};  // scene frame
  Eigen::Vector3d laser{0, 0, 0};  // laser frame
  Eigen::Vector2d pixel{0, 0};     // where the camera sees it (with distortion)
  int primitive = -1;
};

// One unbroken stretch of a laser line on the scene as the camera sees it,
// ordered along the fan (increasing laser X). Its first and last points are
// the exact ends: where the lit surface ends, the line is shadowed or hidden
// from the camera, or leaves the image.
struct TruthPiece {
  int plane = 0;
  std::vector<TruthPoint> points;
};

// Traces every laser plane's fan over the scene in steps of about `step_px`
// image pixels and returns the visible pieces of each stripe.
std::vector<TruthPiece> TraceStripes(const Sensor& sensor, const Scene& scene, double step_px = 0.25);

}  // namespace monosl::sim
