#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace monosl::surface {

// How the grid's smoothness term weighs a second difference:
//   quadratic  its square (thesis eq. 6-9): smooth everywhere, so a step
//              overshoots on both sides and rings for several cells;
//   robust     Huber's function, by iteratively reweighted least squares:
//              quadratic within the surface's own scatter, linear beyond,
//              so a step costs a bounded pull and the fit stops smoothing
//              across it. The data rows are weighed the same way.
enum class GridSmoothing { kQuadratic, kRobust };
const char* ToString(GridSmoothing smoothing);
GridSmoothing GridSmoothingFromString(const std::string& name);  // throws monosl::Error

struct HeightGridOptions {
  double cell_mm = 1.0;    // grid spacing
  double stiffness = 1.0;  // τ of thesis eq. 6-9, relative (gridfit's scaling): larger is smoother, > 0
  double margin_mm = 0.0;  // extra border around the points
  GridSmoothing smoothing = GridSmoothing::kRobust;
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
  // CV_8U, 255 on the nodes of cells whose points the surface does not
  // follow (farther from it than the points' noise explains): cells that
  // straddle a step, or detail finer than the cell. Leave them out of a
  // height statistic.
  cv::Mat edges;
  GridSmoothing smoothing = GridSmoothing::kRobust;
  double noise_mm = 0;  // robust σ of the points about the surface
  int solves = 0;       // least-squares solves (1 with quadratic smoothing)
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
// grid and the point count. With robust smoothing the squares become Huber's
// function (see GridSmoothing).
HeightGrid FitHeightGrid(const std::vector<Eigen::Vector3d>& points, const HeightGridOptions& options);

}  // namespace monosl::surface
