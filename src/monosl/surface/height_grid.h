#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <vector>

namespace monosl::surface {

struct HeightGridOptions {
  double cell_mm = 1.0;    // grid spacing
  double stiffness = 1.0;  // τ of thesis eq. 6-9, relative (gridfit's scaling): larger is smoother, > 0
  double margin_mm = 0.0;  // extra border around the points
  // The solver: densely covered large grids are solved coarse to fine by
  // conjugate gradients (to 1e-10 relative residual), others by a sparse
  // Cholesky factorisation; true factorises always.
  bool always_factorise = false;
  void Check() const;
};

// A regular grid of heights over x, y: node (i, j) at (x0 + i·cell, y0 + j·cell).
struct HeightGrid {
  double x0 = 0, y0 = 0, cell = 1;
  cv::Mat heights;   // CV_32F, rows = y nodes, columns = x nodes; z of the surface (mm)
  cv::Mat support;   // CV_8U, 255 where data points lie within a cell of the node
  int rows() const { return heights.rows; }
  int cols() const { return heights.cols; }
  // Bilinear height at (x, y), NaN outside the grid.
  double At(double x, double y) const;
};

// The regularised gridding of thesis 6.3 (eq. 6-7 … 6-9), after D'Errico's
// gridfit: unknown heights on the nodes, one bilinear interpolation row per
// data point (μ_p x = y), smoothness rows that ask second differences of
// neighbouring nodes along x and y to vanish (ν_p x = 0), and
// min ‖μ_p x − y‖² + τ‖ν_p x‖², solved as a sparse least-squares problem by
// its normal equations. τ is scaled by the ratio of
// the two operators' norms, so 1 balances data and smoothness whatever the
// grid and the point count.
HeightGrid FitHeightGrid(const std::vector<Eigen::Vector3d>& points, const HeightGridOptions& options);

}  // namespace monosl::surface
