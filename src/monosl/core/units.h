#pragma once

#include <cmath>

namespace monosl {

// Angles are radians inside monosl and degrees only at the edges (files, CLI, reports).
constexpr double kRadPerDeg = M_PI / 180.0;
constexpr double kDegPerRad = 180.0 / M_PI;

}  // namespace monosl
