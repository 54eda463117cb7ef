#include "monosl/surface/height_grid.h"

#include <Eigen/SparseCholesky>
#include <Eigen/IterativeLinearSolvers>
#include <Eigen/SparseCore>
#include <algorithm>
#include <cmath>

#include "monosl/core/error.h"
#include "monosl/core/option_check.h"

namespace monosl::surface {

void HeightGridOptions::Check() const {
  const OptionCheck check("height grid options");
  check.Rule(cell_mm > 0.0 && std::isfinite(cell_mm), "cell_mm", cell_mm, "a positive size in mm");
  check.Rule(stiffness > 0.0 && std::isfinite(stiffness), "stiffness", stiffness, "positive");
  check.Rule(margin_mm >= 0.0 && std::isfinite(margin_mm), "margin_mm", margin_mm, "≥ 0");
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

namespace {

// The normal equations of eq. 6-9 live on a 13-point stencil: the bilinear
// rows couple the 3×3 nodes about each node, the second differences reach
// two nodes along x and y. Slots in the order of increasing row index.
constexpr int kSlots = 13;
constexpr int kOffset[kSlots][2] = {{0, -2}, {-1, -1}, {0, -1}, {1, -1}, {-2, 0}, {-1, 0}, {0, 0},
                                    {1, 0},  {2, 0},   {-1, 1}, {0, 1},  {1, 1},  {0, 2}};

int SlotOf(int di, int dj) {
  for (int s = 0; s < kSlots; ++s) {
    if (kOffset[s][0] == di && kOffset[s][1] == dj) return s;
  }
  return -1;
}

struct GridGeometry {
  double x0 = 0, y0 = 0, cell = 1;
  int nx = 2, ny = 2;
  int Node(int i, int j) const { return j * nx + i; }
};

// (AᵀA + λ²LᵀL) z = Aᵀb for one grid.
struct NormalEquations {
  Eigen::SparseMatrix<double> matrix;
  Eigen::VectorXd rhs;
  double lambda = 0;
};

// λ is given, or (when negative) τ·‖A‖₁/‖L‖₁ as in gridfit.
NormalEquations Assemble(const std::vector<Eigen::Vector3d>& points, const GridGeometry& g, double stiffness, double lambda) {
  const int n = g.nx * g.ny;
  std::vector<double> data(static_cast<size_t>(n) * kSlots, 0.0), smooth(static_cast<size_t>(n) * kSlots, 0.0);
  std::vector<double> data_column_sum(n, 0.0), smooth_column_sum(n, 0.0);
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(n);
  // Adds c_a·c_b for the nodes (ia, ja), (ib, jb) of one row to column b.
  auto add = [&](std::vector<double>& to, int ia, int ja, int ib, int jb, double value) {
    to[static_cast<size_t>(g.Node(ib, jb)) * kSlots + SlotOf(ia - ib, ja - jb)] += value;
  };
  for (const Eigen::Vector3d& p : points) {
    const double gx = (p.x() - g.x0) / g.cell, gy = (p.y() - g.y0) / g.cell;
    const int i = std::clamp(static_cast<int>(gx), 0, g.nx - 2), j = std::clamp(static_cast<int>(gy), 0, g.ny - 2);
    const double fx = gx - i, fy = gy - j;
    const int ni[4] = {i, i + 1, i, i + 1}, nj[4] = {j, j, j + 1, j + 1};
    const double w[4] = {(1 - fx) * (1 - fy), fx * (1 - fy), (1 - fx) * fy, fx * fy};
    for (int a = 0; a < 4; ++a) {
      rhs[g.Node(ni[a], nj[a])] += w[a] * p.z();
      data_column_sum[g.Node(ni[a], nj[a])] += std::abs(w[a]);
      for (int b = 0; b < 4; ++b) add(data, ni[a], nj[a], ni[b], nj[b], w[a] * w[b]);
    }
  }
  // Second differences along x, then along y (eq. 6-8).
  const double c[3] = {1.0, -2.0, 1.0};
  for (int j = 0; j < g.ny; ++j) {
    for (int i = 1; i + 1 < g.nx; ++i) {
      for (int a = 0; a < 3; ++a) {
        smooth_column_sum[g.Node(i - 1 + a, j)] += std::abs(c[a]);
        for (int b = 0; b < 3; ++b) add(smooth, i - 1 + a, j, i - 1 + b, j, c[a] * c[b]);
      }
    }
  }
  for (int j = 1; j + 1 < g.ny; ++j) {
    for (int i = 0; i < g.nx; ++i) {
      for (int a = 0; a < 3; ++a) {
        smooth_column_sum[g.Node(i, j - 1 + a)] += std::abs(c[a]);
        for (int b = 0; b < 3; ++b) add(smooth, i, j - 1 + a, i, j - 1 + b, c[a] * c[b]);
      }
    }
  }
  const double data_norm = *std::max_element(data_column_sum.begin(), data_column_sum.end());
  const double smooth_norm = *std::max_element(smooth_column_sum.begin(), smooth_column_sum.end());
  if (lambda < 0) lambda = stiffness * data_norm / std::max(1e-12, smooth_norm);

  NormalEquations out;
  out.rhs = rhs;
  out.lambda = lambda;
  out.matrix.resize(n, n);
  out.matrix.reserve(static_cast<Eigen::Index>(n) * kSlots);
  for (int jc = 0; jc < g.ny; ++jc) {
    for (int ic = 0; ic < g.nx; ++ic) {
      const int column = g.Node(ic, jc);
      out.matrix.startVec(column);
      for (int s = 0; s < kSlots; ++s) {
        const int i = ic + kOffset[s][0], j = jc + kOffset[s][1];
        if (i < 0 || j < 0 || i >= g.nx || j >= g.ny) continue;
        const size_t k = static_cast<size_t>(column) * kSlots + s;
        out.matrix.insertBack(g.Node(i, j), column) = data[k] + lambda * lambda * smooth[k];
      }
    }
  }
  out.matrix.finalize();
  return out;
}

// Grids up to this many nodes are solved directly.
constexpr int kDirectNodes = 64 * 64;
// The share of nodes next to data above which a grid counts as covered.
constexpr double kCoveredShare = 0.9;

Eigen::VectorXd Factorised(const NormalEquations& system) {
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(system.matrix);
  if (solver.info() != Eigen::Success) throw Error("height grid: the least-squares system could not be factorised");
  return solver.solve(system.rhs);
}

// Coarse to fine: the same fit on a grid of twice the cell, interpolated,
// starts conjugate gradients on this one, which then only has to remove
// the fine detail (a cascadic multigrid). The smallest grid is factorised.
// A second difference over cell h is h²·z'', summed over 1/h² nodes, so
// λ/2 on the coarse grid asks for the same smoothness ∫z''² as λ here.
// Where large parts of the grid hold no data, the smoothness rows alone
// decide there and conjugate gradients crawl: `direct` factorises at once.
Eigen::VectorXd Solve(const std::vector<Eigen::Vector3d>& points, const GridGeometry& g, double stiffness, double lambda, bool direct) {
  const NormalEquations system = Assemble(points, g, stiffness, lambda);
  const int n = g.nx * g.ny;
  if (direct || n <= kDirectNodes || g.nx < 8 || g.ny < 8) return Factorised(system);
  GridGeometry coarse = g;
  coarse.cell = 2 * g.cell;
  coarse.nx = (g.nx + 2) / 2;
  coarse.ny = (g.ny + 2) / 2;
  const Eigen::VectorXd zc = Solve(points, coarse, stiffness, 0.5 * system.lambda, false);
  Eigen::VectorXd guess(n);
  for (int j = 0; j < g.ny; ++j) {
    for (int i = 0; i < g.nx; ++i) {
      const int ic = std::min(i / 2, coarse.nx - 2), jc = std::min(j / 2, coarse.ny - 2);
      const double fx = 0.5 * i - ic, fy = 0.5 * j - jc;
      guess[g.Node(i, j)] = (1 - fy) * ((1 - fx) * zc[coarse.Node(ic, jc)] + fx * zc[coarse.Node(ic + 1, jc)]) +
                            fy * ((1 - fx) * zc[coarse.Node(ic, jc + 1)] + fx * zc[coarse.Node(ic + 1, jc + 1)]);
    }
  }
  Eigen::ConjugateGradient<Eigen::SparseMatrix<double>, Eigen::Lower | Eigen::Upper> cg(system.matrix);
  cg.setTolerance(1e-10);
  cg.setMaxIterations(g.nx + g.ny);
  const Eigen::VectorXd z = cg.solveWithGuess(system.rhs, guess);
  // Rare (large holes make the system stiff): the exact factorisation.
  return cg.info() == Eigen::Success ? z : Factorised(system);
}

}  // namespace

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
  GridGeometry geometry;
  geometry.x0 = grid.x0;
  geometry.y0 = grid.y0;
  geometry.cell = grid.cell;
  geometry.nx = nx;
  geometry.ny = ny;
  grid.support = cv::Mat::zeros(ny, nx, CV_8U);
  for (const Eigen::Vector3d& p : points) {
    const int i = std::clamp(static_cast<int>((p.x() - grid.x0) / grid.cell), 0, nx - 2);
    const int j = std::clamp(static_cast<int>((p.y() - grid.y0) / grid.cell), 0, ny - 2);
    for (int dj = 0; dj <= 1; ++dj)
      for (int di = 0; di <= 1; ++di) grid.support.at<uint8_t>(j + dj, i + di) = 255;
  }
  // Mostly covered grids (a dense scan) go coarse to fine; sparse ones are factorised.
  const bool sparse_data = cv::countNonZero(grid.support) < kCoveredShare * grid.support.total();
  const Eigen::VectorXd z = Solve(points, geometry, options.stiffness, -1.0, sparse_data || options.always_factorise);
  grid.heights = cv::Mat(ny, nx, CV_32F);
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) grid.heights.at<float>(j, i) = static_cast<float>(z[geometry.Node(i, j)]);
  return grid;
}

}  // namespace monosl::surface
