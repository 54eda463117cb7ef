#pragma once

// JSON forms of the numbers and geometry monosl writes (result files, truth files).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <nlohmann/json.hpp>

namespace monosl {

// A number, or null where it is not finite (JSON has no NaN).
inline nlohmann::json JsonNumber(double value) { return std::isfinite(value) ? nlohmann::json(value) : nlohmann::json(nullptr); }

// Rounded to `decimals` places, for values printed shorter than their full precision.
inline double Rounded(double value, int decimals) {
  const double scale = std::pow(10.0, decimals);
  return std::round(value * scale) / scale;
}

inline nlohmann::json JsonVector(const Eigen::Vector3d& v) { return nlohmann::json::array({v.x(), v.y(), v.z()}); }

// A pose as its 4×4 matrix, row by row.
inline nlohmann::json JsonPose(const Eigen::Isometry3d& t) {
  nlohmann::json rows = nlohmann::json::array();
  for (int r = 0; r < 4; ++r) rows.push_back(nlohmann::json::array({t(r, 0), t(r, 1), t(r, 2), t(r, 3)}));
  return rows;
}

}  // namespace monosl
