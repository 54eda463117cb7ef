#include "monosl/surface/height_grid.h"

#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <algorithm>
#include <cmath>

#include "monosl/core/error.h"

namespace monosl::surface {

void HeightGridOptions::Check() const {
  if (!(cell_mm > 0.0) || !std::isfinite(cell_mm)) throw Error("height grid: cell must be a positive size in mm");
  if (!(stiffness > 0.0) || !std::isfinite(stiffness)) throw Error("height grid: stiffness must be positive");
  if (margin_mm < 0.0) throw Error("height grid: margin must be ≥ 0");
}

double HeightGrid::At(double x, double y) const {
  const double gx = (x - x0) / cell, gy = (y - y0) / cell;
  if (gx < 0 || gy < 0 || gx > cols() - 1 || gy > rows() - 1) return NAN;
  const int i = std::min(static_cast<int>(gx), cols() - 2), j = std::min(static_cast<int>(gy), rows() - 2);
  const double fx = gx - i, fy = gy - j;
  const float* r0 = heights.ptr<float>(j);
  const float* r1 = heights.ptr<float>(j + 1);
  return (1 - fy) * ((1 - fx) * r0[i] + fx * r0[i + 1]) + fy * ((1 - fx) * r1[i] + fx * r1[i + 1]);
}

HeightGrid FitHeightGrid(const std::vector<Eigen::Vector3d>& points, const HeightGridOptions& options) {
  options.Check();
  if (points.size() < 3) throw Error("height grid: at least 3 points are needed, got " + std::to_string(points.size()));
  double xmin = 1e300, xmax = -1e300, ymin = 1e300, ymax = -1e300;
  for (const Eigen::Vector3d& p : points) {
    xmin = std::min(xmin, p.x());
    xmax = std::max(xmax, p.x());
    ymin = std::min(ymin, p.y());
    ymax = std::max(ymax, p.y());
  }
  HeightGrid grid;
  grid.cell = options.cell_mm;
  grid.x0 = xmin - options.margin_mm;
  grid.y0 = ymin - options.margin_mm;
  const int nx = std::max(2, static_cast<int>(std::ceil((xmax + options.margin_mm - grid.x0) / grid.cell)) + 1);
  const int ny = std::max(2, static_cast<int>(std::ceil((ymax + options.margin_mm - grid.y0) / grid.cell)) + 1);
  if (static_cast<double>(nx) * ny > 4e6) {
    throw Error("height grid: " + std::to_string(nx) + "×" + std::to_string(ny) + " nodes is too many; use a larger cell");
  }
  const int unknowns = nx * ny;
  auto node = [nx](int i, int j) { return j * nx + i; };

  // Data rows: bilinear interpolation of the four nodes around each point (eq. 6-7).
  using Triplet = Eigen::Triplet<double>;
  std::vector<Triplet> data;
  data.reserve(points.size() * 4);
  Eigen::VectorXd b(points.size());
  grid.support = cv::Mat::zeros(ny, nx, CV_8U);
  for (size_t k = 0; k < points.size(); ++k) {
    const double gx = (points[k].x() - grid.x0) / grid.cell, gy = (points[k].y() - grid.y0) / grid.cell;
    const int i = std::clamp(static_cast<int>(gx), 0, nx - 2), j = std::clamp(static_cast<int>(gy), 0, ny - 2);
    const double fx = gx - i, fy = gy - j;
    const int row = static_cast<int>(k);
    data.emplace_back(row, node(i, j), (1 - fx) * (1 - fy));
    data.emplace_back(row, node(i + 1, j), fx * (1 - fy));
    data.emplace_back(row, node(i, j + 1), (1 - fx) * fy);
    data.emplace_back(row, node(i + 1, j + 1), fx * fy);
    b[row] = points[k].z();
    for (int dj = 0; dj <= 1; ++dj)
      for (int di = 0; di <= 1; ++di) grid.support.at<uint8_t>(j + dj, i + di) = 255;
  }
  Eigen::SparseMatrix<double> a(static_cast<int>(points.size()), unknowns);
  a.setFromTriplets(data.begin(), data.end());

  // Smoothness rows: second differences along x and along y (eq. 6-8).
  std::vector<Triplet> smooth;
  int row = 0;
  for (int j = 0; j < ny; ++j) {
    for (int i = 1; i + 1 < nx; ++i, ++row) {
      smooth.emplace_back(row, node(i - 1, j), 1.0);
      smooth.emplace_back(row, node(i, j), -2.0);
      smooth.emplace_back(row, node(i + 1, j), 1.0);
    }
  }
  for (int j = 1; j + 1 < ny; ++j) {
    for (int i = 0; i < nx; ++i, ++row) {
      smooth.emplace_back(row, node(i, j - 1), 1.0);
      smooth.emplace_back(row, node(i, j), -2.0);
      smooth.emplace_back(row, node(i, j + 1), 1.0);
    }
  }
  Eigen::SparseMatrix<double> l(row, unknowns);
  l.setFromTriplets(smooth.begin(), smooth.end());

  // τ relative to the operators' sizes (gridfit: λ = τ·‖A‖₁/‖L‖₁), then eq. 6-9.
  auto one_norm = [](const Eigen::SparseMatrix<double>& m) {
    double best = 0;
    for (int c = 0; c < m.outerSize(); ++c) {
      double sum = 0;
      for (Eigen::SparseMatrix<double>::InnerIterator it(m, c); it; ++it) sum += std::abs(it.value());
      best = std::max(best, sum);
    }
    return best;
  };
  const double lambda = options.stiffness * one_norm(a) / std::max(1e-12, one_norm(l));
  const Eigen::SparseMatrix<double> normal = Eigen::SparseMatrix<double>(a.transpose() * a) +
                                             lambda * lambda * Eigen::SparseMatrix<double>(l.transpose() * l);
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(normal);
  if (solver.info() != Eigen::Success) throw Error("height grid: the least-squares system could not be factorised");
  const Eigen::VectorXd z = solver.solve(a.transpose() * b);
  grid.heights = cv::Mat(ny, nx, CV_32F);
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) grid.heights.at<float>(j, i) = static_cast<float>(z[node(i, j)]);
  return grid;
}

}  // namespace monosl::surface
