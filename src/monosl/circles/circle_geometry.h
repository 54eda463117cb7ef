#pragma once

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "monosl/circles/circle.h"

namespace monosl::circles {

// The circle through three points (thesis eq. 3-12 … 3-16); empty when
// they are (nearly) on one line.
std::optional<Circle> CircleThroughThreePoints(const Eigen::Vector2d& p1, const Eigen::Vector2d& p2, const Eigen::Vector2d& p3);

// Least-squares circle through points: the algebraic (Kåsa) fit, then —
// when `geometric` — Gauss–Newton on the geometric distances. `rms`
// receives the points' RMS distance from the circle. Empty for fewer than
// three points or a line.
std::optional<Circle> FitCircle(const std::vector<Eigen::Vector2d>& points, double* rms = nullptr, bool geometric = true);

// Gauss–Newton on the geometric distances from a starting circle.
Circle RefineCircle(const std::vector<Eigen::Vector2d>& points, Circle start, int iterations = 5);

// The integer pixels of a circle of radius round(r) about the rounded
// centre, by the midpoint circle algorithm (thesis 3.2.2.2), each once.
std::vector<Eigen::Vector2i> MidpointCircle(const Eigen::Vector2d& centre, double radius);

// Vertex indices of a closed pixel contour simplified by Douglas–Peucker
// with tolerance `epsilon`, in contour order (thesis 3.2.2.2: corners).
std::vector<int> DouglasPeuckerClosed(const std::vector<Eigen::Vector2d>& contour, double epsilon);

}  // namespace monosl::circles
