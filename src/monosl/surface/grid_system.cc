#include "monosl/surface/grid_system.h"

#include <Eigen/SparseCholesky>
#include <algorithm>
#include <cmath>

#include "monosl/core/error.h"

namespace monosl::surface {
namespace {

double WeightOf(const std::vector<double>& weights, size_t k) { return weights.empty() ? 1.0 : weights[k]; }

// The corners of a cell, in the order of GridPoints' weights, and the
// second-difference coefficients of eq. 6-8.
constexpr int kDi[4] = {0, 1, 0, 1}, kDj[4] = {0, 0, 1, 1};
constexpr double kSecond[3] = {1.0, -2.0, 1.0};

// The forward offset index of (di, dj), −1 for the offsets before a node or off the stencil.
constexpr int ForwardOf(int di, int dj) {
  for (int f = 0; f < GridOperator::kForward; ++f) {
    if (GridOperator::kOffset[f][0] == di && GridOperator::kOffset[f][1] == dj) return f;
  }
  return -1;
}

// The forward offset from a cell's corner a to its corner b (−1: b lies before a).
struct CornerOffsets {
  int forward[4][4];
  constexpr CornerOffsets() : forward{} {
    for (int a = 0; a < 4; ++a)
      for (int b = 0; b < 4; ++b) forward[a][b] = ForwardOf(kDi[b] - kDi[a], kDj[b] - kDj[a]);
  }
};
constexpr CornerOffsets kCornerOffsets;

// ‖L‖₁'s share from one axis of n nodes: the largest sum of |coefficients| of the second differences holding one node.
double AxisNorm(int n) { return n < 3 ? 0.0 : n == 3 ? 2.0 : n == 4 ? 3.0 : 4.0; }

// The bilinear weights of a point at (fx, fy) in its cell.
void Bilinear(double fx, double fy, double mu[4]) {
  mu[0] = (1 - fx) * (1 - fy);
  mu[1] = fx * (1 - fy);
  mu[2] = (1 - fx) * fy;
  mu[3] = fx * fy;
}

// The grid of twice the cell over the same area, and the bilinear
// interpolation of its heights zc onto the grid g.
GridGeometry CoarserGrid(const GridGeometry& g) {
  GridGeometry coarse = g;
  coarse.cell = 2 * g.cell;
  coarse.nx = (g.nx + 2) / 2;
  coarse.ny = (g.ny + 2) / 2;
  return coarse;
}

Eigen::VectorXd Prolong(const Eigen::VectorXd& zc, const GridGeometry& coarse, const GridGeometry& g) {
  Eigen::VectorXd z(g.Nodes());
  for (int j = 0; j < g.ny; ++j) {
    for (int i = 0; i < g.nx; ++i) {
      const int ic = std::min(i / 2, coarse.nx - 2), jc = std::min(j / 2, coarse.ny - 2);
      const double fx = 0.5 * i - ic, fy = 0.5 * j - jc;
      z[g.Node(i, j)] = (1 - fy) * ((1 - fx) * zc[coarse.Node(ic, jc)] + fx * zc[coarse.Node(ic + 1, jc)]) +
                        fy * ((1 - fx) * zc[coarse.Node(ic, jc + 1)] + fx * zc[coarse.Node(ic + 1, jc + 1)]);
    }
  }
  return z;
}

// Grids up to this many nodes are solved directly.
constexpr int kDirectNodes = 64 * 64;

// Coarse to fine: the same fit on a grid of twice the cell, interpolated,
// starts conjugate gradients on this one, which then only has to remove
// the fine detail (a cascadic multigrid). The smallest grid is factorised.
// A second difference over cell h is h²·z'', summed over 1/h² nodes, so
// λ/2 on the coarse grid asks for the same smoothness ∫z''² as λ here.
// Where large parts of the grid hold no data, the smoothness rows alone
// decide there and conjugate gradients crawl: `direct` factorises at once.
Eigen::VectorXd Cascade(const std::vector<Eigen::Vector3d>& points, const GridPoints& located, const GridGeometry& g, double stiffness,
                        double lambda, bool direct, double* lambda_used) {
  const NormalEquations system = AssembleGrid(located, g, stiffness, lambda);
  if (lambda_used) *lambda_used = system.lambda;
  const int n = g.Nodes();
  if (direct || n <= kDirectNodes || g.nx < 8 || g.ny < 8) return Factorised(system);
  const GridGeometry coarse = CoarserGrid(g);
  Eigen::VectorXd z = Prolong(Cascade(points, LocatePoints(points, coarse), coarse, stiffness, 0.5 * system.lambda, false, nullptr), coarse, g);
  // Rare (large holes make the system stiff): the exact factorisation.
  return ConjugateGradients(system, 1e-10, g.nx + g.ny, &z) ? z : Factorised(system);
}

}  // namespace

GridPoints LocatePoints(const std::vector<Eigen::Vector3d>& points, const GridGeometry& g) {
  std::vector<int> cell_of(points.size());
  GridPoints out;
  out.start.assign(g.Cells() + 1, 0);
  for (size_t k = 0; k < points.size(); ++k) {
    const int i = std::clamp(static_cast<int>((points[k].x() - g.x0) / g.cell), 0, g.nx - 2);
    const int j = std::clamp(static_cast<int>((points[k].y() - g.y0) / g.cell), 0, g.ny - 2);
    cell_of[k] = j * g.CellsX() + i;
    ++out.start[cell_of[k] + 1];
  }
  for (int c = 0; c < g.Cells(); ++c) out.start[c + 1] += out.start[c];
  std::vector<int> next(out.start.begin(), out.start.end() - 1);
  out.fx.resize(points.size());
  out.fy.resize(points.size());
  out.z.resize(points.size());
  for (size_t k = 0; k < points.size(); ++k) {
    const int c = cell_of[k], slot = next[c]++;
    out.fx[slot] = (points[k].x() - g.x0) / g.cell - c % g.CellsX();
    out.fy[slot] = (points[k].y() - g.y0) / g.cell - c / g.CellsX();
    out.z[slot] = points[k].z();
  }
  return out;
}

void InterpolatePoints(const GridPoints& points, const GridGeometry& g, const Eigen::VectorXd& z, std::vector<double>* out) {
  out->resize(points.size());
  double* heights = out->data();
  ForEachCell(points, g, [&](int, int n, int begin, int end) {
    const double z00 = z[n], z10 = z[n + 1], z01 = z[n + g.nx], z11 = z[n + g.nx + 1];
    for (int k = begin; k < end; ++k) {
      const double a = points.fx[k], b = points.fy[k];
      heights[k] = (1 - b) * ((1 - a) * z00 + a * z10) + b * ((1 - a) * z01 + a * z11);
    }
  });
}

GridOperator::GridOperator(const GridGeometry& g) : g_(g) {
  for (Eigen::VectorXd& c : c_) c = Eigen::VectorXd::Zero(g.Nodes());
}

void GridOperator::SetZero() {
  for (Eigen::VectorXd& c : c_) c.setZero();
}

// Row by row in gather form: each node's output is summed once from its
// 13 neighbours, the six before it through their forward coefficients. A
// coefficient to a neighbour off the grid is 0, so away from the first and
// last two rows the sum needs no bounds: that part runs unchecked.
void GridOperator::Apply(const Eigen::VectorXd& x, Eigen::VectorXd* y) const {
  const int nodes = g_.Nodes();
  y->resize(nodes);
  double* out = y->data();
  const double* in = x.data();
  int step[kForward];
  const double* c[kForward];
  for (int f = 0; f < kForward; ++f) {
    step[f] = kOffset[f][1] * g_.nx + kOffset[f][0];
    c[f] = c_[f].data();
  }
  auto checked = [&](int n) {
    double sum = c[0][n] * in[n];
    for (int f = 1; f < kForward; ++f) {
      if (n + step[f] < nodes) sum += c[f][n] * in[n + step[f]];
      if (n - step[f] >= 0) sum += c[f][n - step[f]] * in[n - step[f]];
    }
    out[n] = sum;
  };
  const int guard = std::min(nodes, 2 * g_.nx + 1);
  for (int n = 0; n < guard; ++n) checked(n);
  const int s1 = step[1], s2 = step[2], s3 = step[3], s4 = step[4], s5 = step[5], s6 = step[6];
  const double *__restrict c0 = c[0], *__restrict c1 = c[1], *__restrict c2 = c[2], *__restrict c3 = c[3], *__restrict c4 = c[4],
                           *__restrict c5 = c[5], *__restrict c6 = c[6], *__restrict x_in = in;
  double* __restrict y_out = out;
#pragma GCC ivdep
  for (int n = guard; n < nodes - guard; ++n) {
    y_out[n] = c0[n] * x_in[n] + c1[n] * x_in[n + s1] + c1[n - s1] * x_in[n - s1] + c2[n] * x_in[n + s2] + c2[n - s2] * x_in[n - s2] +
               c3[n] * x_in[n + s3] + c3[n - s3] * x_in[n - s3] + c4[n] * x_in[n + s4] + c4[n - s4] * x_in[n - s4] +
               c5[n] * x_in[n + s5] + c5[n - s5] * x_in[n - s5] + c6[n] * x_in[n + s6] + c6[n - s6] * x_in[n - s6];
  }
  for (int n = std::max(guard, nodes - guard); n < nodes; ++n) checked(n);
}

Eigen::SparseMatrix<double> GridOperator::LowerTriangle() const {
  Eigen::SparseMatrix<double> m(g_.Nodes(), g_.Nodes());
  m.reserve(static_cast<Eigen::Index>(g_.Nodes()) * kForward);
  for (int j = 0; j < g_.ny; ++j) {
    for (int i = 0; i < g_.nx; ++i) {
      const int column = g_.Node(i, j);
      m.startVec(column);
      for (int f = 0; f < kForward; ++f) {
        const int ri = i + kOffset[f][0], rj = j + kOffset[f][1];
        if (ri >= 0 && ri < g_.nx && rj < g_.ny) m.insertBack(g_.Node(ri, rj), column) = c_[f][column];
      }
    }
  }
  m.finalize();
  return m;
}

NormalEquations AssembleGrid(const GridPoints& points, const GridGeometry& g, double stiffness, double lambda, const RowWeights& weights) {
  NormalEquations system{GridOperator(g), Eigen::VectorXd::Zero(g.Nodes()), lambda};
  AssembleGrid(points, g, stiffness, lambda, weights, &system);
  return system;
}

void AssembleGrid(const GridPoints& points, const GridGeometry& g, double stiffness, double lambda, const RowWeights& weights,
                  NormalEquations* system) {
  NormalEquations& out = *system;
  out.matrix.SetZero();
  out.rhs.setZero();
  out.lambda = lambda;
  // The data rows, cell by cell: each cell's points couple its four corners.
  Eigen::VectorXd column_sum = Eigen::VectorXd::Zero(lambda < 0 ? g.Nodes() : 0);
  ForEachCell(points, g, [&](int, int corner, int begin, int end) {
    double block[4][4] = {{0}}, rhs[4] = {0}, sum[4] = {0};
    for (int k = begin; k < end; ++k) {
      double mu[4];
      Bilinear(points.fx[k], points.fy[k], mu);
      const double w = WeightOf(weights.points, k);
      for (int a = 0; a < 4; ++a) {
        for (int b = a; b < 4; ++b) block[a][b] += w * mu[a] * mu[b];
        rhs[a] += w * mu[a] * points.z[k];
        sum[a] += mu[a];
      }
    }
    for (int a = 0; a < 4; ++a) {
      const int node = corner + kDj[a] * g.nx + kDi[a];
      out.rhs[node] += rhs[a];
      if (column_sum.size()) column_sum[node] += sum[a];
      for (int b = 0; b < 4; ++b) {
        const int f = kCornerOffsets.forward[a][b];
        if (f >= 0) out.matrix.coefficients(f)[node] += block[std::min(a, b)][std::max(a, b)];
      }
    }
  });
  if (lambda < 0) {
    // ‖L‖₁: the largest column sum of the second-difference operator.
    const double smooth_norm = AxisNorm(g.nx) + AxisNorm(g.ny);
    lambda = stiffness * column_sum.maxCoeff() / std::max(1e-12, smooth_norm);
    out.lambda = lambda;
  }
  // The second differences along x and along y (eq. 6-8), each row weighted by its middle node's weight.
  const double lambda2 = lambda * lambda;
  for (int j = 0; j < g.ny; ++j) {
    for (int i = 0; i < g.nx; ++i) {
      const int middle = g.Node(i, j);
      for (int axis = 0; axis < 2; ++axis) {
        const int di = axis == 0, dj = axis == 1;
        if ((axis == 0 && (i < 1 || i > g.nx - 2)) || (axis == 1 && (j < 1 || j > g.ny - 2))) continue;
        const double w = lambda2 * WeightOf(axis == 0 ? weights.along_x : weights.along_y, middle);
        // Offsets 0, 1 and 2 nodes along the axis: forward indices 0, 1, 2 along x and 0, 4, 6 along y.
        const int forward[3] = {0, axis == 0 ? 1 : 4, axis == 0 ? 2 : 6};
        for (int a = -1; a <= 1; ++a) {
          const int node = middle + a * (dj * g.nx + di);
          for (int b = a; b <= 1; ++b) out.matrix.coefficients(forward[b - a])[node] += w * kSecond[1 + a] * kSecond[1 + b];
        }
      }
    }
  }
}

bool ConjugateGradients(const NormalEquations& system, double tolerance, int max_iterations, Eigen::VectorXd* x,
                        ConjugateGradientStorage* storage, double start_share) {
  const double rhs_norm = system.rhs.norm();
  if (rhs_norm == 0) {
    x->setZero();
    return true;
  }
  const Eigen::Index n = x->size();
  ConjugateGradientStorage local;
  ConjugateGradientStorage& work = storage ? *storage : local;
  Eigen::VectorXd &r = work.residual, &q = work.product, &p = work.direction, &inverse_diagonal = work.inverse_diagonal;
  inverse_diagonal = system.matrix.diagonal().cwiseInverse();
  system.matrix.Apply(*x, &q);
  r = system.rhs - q;
  p = inverse_diagonal.cwiseProduct(r);
  double rz = r.dot(p), rr = r.squaredNorm();
  const double limit = std::max(tolerance * tolerance * rhs_norm * rhs_norm, start_share * start_share * rr);
  double* xs = x->data();
  double* rs = r.data();
  double* ps = p.data();
  const double* qs = q.data();
  const double* d = inverse_diagonal.data();
  for (int k = 0; k < max_iterations; ++k) {
    if (rr <= limit) return true;
    system.matrix.Apply(p, &q);
    const double alpha = rz / p.dot(q);
    // One pass updates x and r and sums r·D⁻¹r and r·r; a second turns p.
    double rz_next = 0;
    rr = 0;
    for (Eigen::Index i = 0; i < n; ++i) {
      xs[i] += alpha * ps[i];
      rs[i] -= alpha * qs[i];
      rz_next += rs[i] * d[i] * rs[i];
      rr += rs[i] * rs[i];
    }
    const double beta = rz_next / rz;
    for (Eigen::Index i = 0; i < n; ++i) ps[i] = d[i] * rs[i] + beta * ps[i];
    rz = rz_next;
  }
  return rr <= limit;
}

Eigen::VectorXd Factorised(const NormalEquations& system) {
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Lower> solver(system.matrix.LowerTriangle());
  if (solver.info() != Eigen::Success) throw Error("height grid: the least-squares system could not be factorised");
  return solver.solve(system.rhs);
}

Eigen::VectorXd SolveGrid(const std::vector<Eigen::Vector3d>& points, const GridPoints& located, const GridGeometry& g, double stiffness,
                          bool direct, double* lambda) {
  return Cascade(points, located, g, stiffness, -1.0, direct, lambda);
}

void SecondDifferences(const Eigen::VectorXd& z, const GridGeometry& g, std::vector<double>* along_x, std::vector<double>* along_y) {
  along_x->assign(g.Nodes(), 0.0);
  along_y->assign(g.Nodes(), 0.0);
  for (int j = 0; j < g.ny; ++j) {
    for (int i = 0; i < g.nx; ++i) {
      const int k = g.Node(i, j);
      if (i > 0 && i + 1 < g.nx) (*along_x)[k] = z[k - 1] - 2 * z[k] + z[k + 1];
      if (j > 0 && j + 1 < g.ny) (*along_y)[k] = z[k - g.nx] - 2 * z[k] + z[k + g.nx];
    }
  }
}

}  // namespace monosl::surface
