#pragma once

// The sparse least-squares system behind a height grid (thesis eq. 6-7 … 6-9):
// its normal equations held as their 13-point stencil, assembled from the
// points cell by cell, and its solvers. Used by height_grid.cc only.
//
// Every array here holds one value per node or per point, so a grid of a
// million nodes allocates nothing larger than a few MB at a time. Large
// fresh allocations cost their page faults on every use, so the solvers that
// run many times in one fit take their storage from the caller.
#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <array>
#include <vector>

namespace monosl::surface {

struct GridGeometry {
  double x0 = 0, y0 = 0, cell = 1;
  int nx = 2, ny = 2;
  int Node(int i, int j) const { return j * nx + i; }
  int Nodes() const { return nx * ny; }
  int CellsX() const { return nx - 1; }
  int Cells() const { return (nx - 1) * (ny - 1); }
};

// The points located on one grid, sorted by cell: cell c = j·(nx − 1) + i
// holds points [start[c], start[c + 1]), each with its place (fx, fy) ∈
// [0, 1]² in the cell and its height. A point's bilinear interpolation row
// (μ_p of eq. 6-7) weighs the cell's corners (i, j), (i+1, j), (i, j+1),
// (i+1, j+1) by (1−fx)(1−fy), fx(1−fy), (1−fx)fy, fx·fy. Points outside
// the grid are clamped onto its border cells.
struct GridPoints {
  std::vector<int> start;
  std::vector<double> fx, fy, z;
  size_t size() const { return z.size(); }
  int Count(int cell) const { return start[cell + 1] - start[cell]; }
};
GridPoints LocatePoints(const std::vector<Eigen::Vector3d>& points, const GridGeometry& g);

// Calls f(cell, corner node, first point, end point) for every cell with points.
template <typename F>
void ForEachCell(const GridPoints& points, const GridGeometry& g, F f) {
  for (int c = 0; c < g.Cells(); ++c) {
    if (points.start[c] < points.start[c + 1]) f(c, c / g.CellsX() * g.nx + c % g.CellsX(), points.start[c], points.start[c + 1]);
  }
}

// The interpolated heights of the surface z at every point, in GridPoints' order.
void InterpolatePoints(const GridPoints& points, const GridGeometry& g, const Eigen::VectorXd& z, std::vector<double>* heights);

// Weights of the rows of the least-squares problem (1: plain least squares):
// one per data point (in GridPoints' order), and one per second-difference
// row along x and along y, indexed by the row's middle node. An empty vector
// means all 1.
struct RowWeights {
  std::vector<double> points, along_x, along_y;
};

// The symmetric matrix of the normal equations as its stencil: for every
// node the coefficients of the seven offsets (di, dj) at or after it in
// node order; the six before follow by symmetry.
class GridOperator {
 public:
  static constexpr int kForward = 7;
  static constexpr int kOffset[kForward][2] = {{0, 0}, {1, 0}, {2, 0}, {-1, 1}, {0, 1}, {1, 1}, {0, 2}};

  explicit GridOperator(const GridGeometry& g);
  const GridGeometry& geometry() const { return g_; }
  Eigen::VectorXd& coefficients(int offset) { return c_[offset]; }
  const Eigen::VectorXd& diagonal() const { return c_[0]; }
  void SetZero();
  // y = A·x.
  void Apply(const Eigen::VectorXd& x, Eigen::VectorXd* y) const;
  // The lower triangle as a sparse matrix, for a factorisation.
  Eigen::SparseMatrix<double> LowerTriangle() const;

 private:
  GridGeometry g_;
  std::array<Eigen::VectorXd, kForward> c_;
};

// (AᵀWA + λ² LᵀWL) z = AᵀWb for one grid.
struct NormalEquations {
  GridOperator matrix;
  Eigen::VectorXd rhs;
  double lambda = 0;
};

// λ is given, or (when negative) τ·‖A‖₁/‖L‖₁ of the unweighted operators, as in gridfit.
NormalEquations AssembleGrid(const GridPoints& points, const GridGeometry& g, double stiffness, double lambda, const RowWeights& weights = {});
// The same into *system, whose storage (made for the grid g) is reused.
void AssembleGrid(const GridPoints& points, const GridGeometry& g, double stiffness, double lambda, const RowWeights& weights,
                  NormalEquations* system);

// The vectors conjugate gradients work in, kept by a caller that solves many times.
struct ConjugateGradientStorage {
  Eigen::VectorXd residual, product, direction, inverse_diagonal;
};

// Preconditioned (Jacobi) conjugate gradients from *x until the residual is
// `tolerance` of the right-hand side's norm, or `start_share` of the
// residual it started from if that is larger (a solve from a nearby answer
// need only remove most of what is left); false if `max_iterations` do not
// reach it.
bool ConjugateGradients(const NormalEquations& system, double tolerance, int max_iterations, Eigen::VectorXd* x,
                        ConjugateGradientStorage* storage = nullptr, double start_share = 0);

// The exact solution by a sparse Cholesky (LDLᵀ) factorisation; throws monosl::Error if it fails.
Eigen::VectorXd Factorised(const NormalEquations& system);

// The plain least-squares heights (all weights 1) and the λ used. Covered
// grids are solved coarse to fine by conjugate gradients; `direct`
// factorises at once.
Eigen::VectorXd SolveGrid(const std::vector<Eigen::Vector3d>& points, const GridPoints& located, const GridGeometry& g, double stiffness,
                          bool direct, double* lambda);

// The second differences of z along x and along y, indexed by the middle
// node (0 where a node has no neighbour on both sides).
void SecondDifferences(const Eigen::VectorXd& z, const GridGeometry& g, std::vector<double>* along_x, std::vector<double>* along_y);

}  // namespace monosl::surface
