#pragma once

#include <Eigen/Core>
#include <limits>
#include <optional>
#include <string>

#include "monosl/surface/height_grid.h"

namespace monosl::surface {

struct LandingOptions {
  double footprint_mm = 300.0;      // side of the square footprint, centred on `centre`
  std::optional<Eigen::Vector2d> centre;  // (x, y) in the grid's frame; default: the grid's centre
  double max_slope_deg = 10.0;      // steeper ground is unsafe
  double max_roughness_mm = 5.0;    // RMS of the ground about its plane
  double max_step_mm = 20.0;        // largest height difference within `step_window_mm`
  double step_window_mm = 5.0;      // the neighbourhood a step is looked for in (the grid smooths a step over a few cells)
  double min_coverage = 0.5;        // share of the footprint's cells that must lie within `reach_mm` of data
  double reach_mm = 6.0;            // how far from the nearest measured cell a cell counts as seen (stripe spacing)
  Eigen::Vector3d up{0, 0, -1};     // the direction away from the ground (laser frame: towards the sensor)
  void Check() const;
};

enum class LandingVerdict { kUnknown, kSafe, kUnsafe };  // unknown: too little data to judge

struct LandingAssessment {
  LandingVerdict verdict = LandingVerdict::kUnknown;
  std::string reason;
  double slope_deg = std::numeric_limits<double>::quiet_NaN();
  double roughness_mm = std::numeric_limits<double>::quiet_NaN();
  double largest_step_mm = std::numeric_limits<double>::quiet_NaN();
  double coverage = 0.0;
};

// Landing-site assessment (thesis 6.1): within the footprint, the slope of
// the plane through the grid's heights (the angle between its normal and
// `up`), the roughness (RMS of the heights about that plane), and the
// largest step: the largest height difference within a small neighbourhood;
// safe when all are within limits.
// Too little data in the footprint gives "unknown", not a guess.
LandingAssessment AssessLanding(const HeightGrid& grid, const LandingOptions& options = {});

}  // namespace monosl::surface
