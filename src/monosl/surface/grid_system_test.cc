#include "monosl/surface/grid_system.h"

#include <gtest/gtest.h>

#include <random>

namespace monosl::surface {
namespace {

// Points at random over a grid of nx × ny nodes (cell 1, origin 0), with random heights.
GridPoints RandomPoints(const GridGeometry& g, int count, unsigned seed) {
  std::mt19937 random(seed);
  std::uniform_real_distribution<double> x(0.0, g.nx - 1.0), y(0.0, g.ny - 1.0), z(-2.0, 2.0);
  std::vector<Eigen::Vector3d> points;
  for (int k = 0; k < count; ++k) points.emplace_back(x(random), y(random), z(random));
  return LocatePoints(points, g);
}

// The stencil's product, border rows and columns included, against the
// sparse matrix it stands for, with random row weights so that no two
// coefficients are alike.
TEST(GridSystem, StencilProductIsTheMatrixProduct) {
  for (const auto& [nx, ny] : {std::pair{9, 7}, std::pair{3, 12}, std::pair{20, 20}}) {
    GridGeometry g;
    g.nx = nx;
    g.ny = ny;
    const GridPoints points = RandomPoints(g, 6 * nx * ny, nx * 31 + ny);
    std::mt19937 random(7);
    std::uniform_real_distribution<double> weight(0.1, 1.0);
    RowWeights weights;
    for (size_t k = 0; k < points.size(); ++k) weights.points.push_back(weight(random));
    for (int n = 0; n < g.Nodes(); ++n) {
      weights.along_x.push_back(weight(random));
      weights.along_y.push_back(weight(random));
    }
    const NormalEquations system = AssembleGrid(points, g, 1.0, -1.0, weights);
    const Eigen::SparseMatrix<double> lower = system.matrix.LowerTriangle();
    const Eigen::VectorXd x = Eigen::VectorXd::Random(g.Nodes());
    const Eigen::VectorXd expected = lower.selfadjointView<Eigen::Lower>() * x;
    Eigen::VectorXd product;
    system.matrix.Apply(x, &product);
    EXPECT_LT((product - expected).lpNorm<Eigen::Infinity>(), 1e-12 * expected.lpNorm<Eigen::Infinity>()) << nx << "×" << ny;

    // Assembling again into the same storage gives the same system.
    NormalEquations again = AssembleGrid(points, g, 1.0, -1.0);
    AssembleGrid(points, g, 1.0, -1.0, weights, &again);
    Eigen::VectorXd reassembled;
    again.matrix.Apply(x, &reassembled);
    EXPECT_EQ(reassembled, product);
    EXPECT_EQ(again.rhs, system.rhs);
  }
}

// Conjugate gradients reach the factorised answer; from a nearby start with
// a start share they stop early, having removed that share of the residual.
TEST(GridSystem, ConjugateGradientsReachTheFactorisedAnswer) {
  GridGeometry g;
  g.nx = 24;
  g.ny = 18;
  const GridPoints points = RandomPoints(g, 4000, 3);
  const NormalEquations system = AssembleGrid(points, g, 1.0, -1.0);
  const Eigen::VectorXd exact = Factorised(system);
  Eigen::VectorXd z = Eigen::VectorXd::Zero(g.Nodes());
  ConjugateGradientStorage storage;
  ASSERT_TRUE(ConjugateGradients(system, 1e-12, 5000, &z, &storage));
  EXPECT_LT((z - exact).lpNorm<Eigen::Infinity>(), 1e-8);

  Eigen::VectorXd nearby = exact + 0.01 * Eigen::VectorXd::Random(g.Nodes());
  Eigen::VectorXd product;
  system.matrix.Apply(nearby, &product);
  const double start = (system.rhs - product).norm();
  ASSERT_TRUE(ConjugateGradients(system, 1e-12, 5000, &nearby, &storage, 1e-3));
  system.matrix.Apply(nearby, &product);
  const double end = (system.rhs - product).norm();
  EXPECT_LE(end, 1e-3 * start * (1 + 1e-9));
  EXPECT_GT(end, 1e-12 * system.rhs.norm());  // it stopped at the share, not at the tolerance
}

}  // namespace
}  // namespace monosl::surface
