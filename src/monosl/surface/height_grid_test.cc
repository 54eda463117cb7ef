#include "monosl/surface/height_grid.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "monosl/core/error.h"
#include "monosl/core/statistics.h"
#include "monosl/core/units.h"

namespace monosl::surface {
namespace {

// `count` points of z = f(x, y) at random over [0, side]², with 5 µm of noise.
template <typename Surface>
std::vector<Eigen::Vector3d> SampleSurface(Surface f, double side, int count, unsigned seed) {
  std::mt19937 random(seed);
  std::uniform_real_distribution<double> u(0.0, side);
  std::normal_distribution<double> noise(0.0, 0.005);
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < count; ++i) {
    const double x = u(random), y = u(random);
    points.emplace_back(x, y, f(x, y) + noise(random));
  }
  return points;
}

TEST(HeightGrid, FollowsAnAnalyticSurface) {
  auto f = [](double x, double y) { return 0.004 * x * x - 0.2 * y + 2.0 * std::sin(x / 8.0); };
  const std::vector<Eigen::Vector3d> points = SampleSurface(f, 60.0, 20000, 3);
  HeightGridOptions options;
  options.cell_mm = 1.0;
  options.stiffness = 0.1;
  const HeightGrid grid = FitHeightGrid(points, options);
  EXPECT_GE(grid.cols(), 60);
  double worst = 0;
  for (double y = 5; y <= 55; y += 2.5) {
    for (double x = 5; x <= 55; x += 2.5) worst = std::max(worst, std::abs(grid.At(x, y) - f(x, y)));
  }
  EXPECT_LT(worst, 0.02);
  EXPECT_TRUE(std::isnan(grid.At(-5, 10)));
  options.cell_mm = 0;
  EXPECT_THROW(FitHeightGrid(points, options), Error);
}

// A grid of 130×130 nodes, densely covered: solved coarse to fine by
// conjugate gradients rather than factorised; the answer must be as good.
TEST(HeightGrid, LargeDenseGridFollowsAnAnalyticSurface) {
  auto f = [](double x, double y) { return 3.0 * std::sin(x / 15.0) * std::cos(y / 25.0) + 0.01 * x * y / 10.0; };
  const std::vector<Eigen::Vector3d> points = SampleSurface(f, 129.0, 60000, 4);
  HeightGridOptions options;
  options.stiffness = 0.1;
  options.smoothing = GridSmoothing::kQuadratic;  // one solve, by either solver
  const HeightGrid grid = FitHeightGrid(points, options);
  EXPECT_GE(grid.cols() * grid.rows(), 120 * 120);
  double worst = 0;
  for (double y = 5; y <= 124; y += 3.0) {
    for (double x = 5; x <= 124; x += 3.0) worst = std::max(worst, std::abs(grid.At(x, y) - f(x, y)));
  }
  EXPECT_LT(worst, 0.03);  // the smoothing's own bias on this surface
  options.always_factorise = true;
  const HeightGrid exact = FitHeightGrid(points, options);
  double difference = 0;
  for (int j = 0; j < grid.rows(); ++j)
    for (int i = 0; i < grid.cols(); ++i) difference = std::max(difference, std::abs<double>(grid.heights.at<float>(j, i) - exact.heights.at<float>(j, i)));
  EXPECT_LT(difference, 1e-5);
}

// Points of z = f(x, y) over [0, side]² as a scan lays them: lines along x
// every `line_mm` in y, a point every 0.1 mm along each, Gaussian noise σ.
template <typename Surface>
std::vector<Eigen::Vector3d> ScanLines(Surface f, double side, double line_mm, double sigma, unsigned seed) {
  std::mt19937 random(seed);
  std::normal_distribution<double> noise(0.0, sigma);
  std::vector<Eigen::Vector3d> points;
  for (double y = 0; y <= side; y += line_mm)
    for (double x = 0; x <= side; x += 0.1) points.emplace_back(x, y, f(x, y) + noise(random));
  return points;
}

// A 20 mm square box, 6 mm high, turned 20° about its centre (30, 30), on a base plane at 0.
constexpr double kBoxHeight = 6.0;
double BoxEdgeDistance(double x, double y) {  // signed: negative inside
  const double c = std::cos(-20 * kRadPerDeg), s = std::sin(-20 * kRadPerDeg);
  const double u = c * (x - 30) - s * (y - 30), v = s * (x - 30) + c * (y - 30);
  const double qx = std::abs(u) - 10, qy = std::abs(v) - 10;
  const double outside = std::hypot(std::max(qx, 0.0), std::max(qy, 0.0));
  return outside > 0 ? outside : std::max(qx, qy);
}
double Box(double x, double y) { return BoxEdgeDistance(x, y) < 0 ? kBoxHeight : 0.0; }

// A scan of the box as the sensor sees it: lines 1.3 mm apart, and no
// points in the shadow the box casts on the base, 3 mm beyond its edges towards +y.
std::vector<Eigen::Vector3d> BoxScan() {
  std::vector<Eigen::Vector3d> points;
  for (const Eigen::Vector3d& p : ScanLines(Box, 60.0, 0.45, 0.02, 1)) {
    const double d = BoxEdgeDistance(p.x(), p.y());
    if (d > 0 && d < 3 && BoxEdgeDistance(p.x(), p.y() - d - 0.01) < d) continue;
    points.push_back(p);
  }
  return points;
}

HeightGrid FitBox(GridSmoothing smoothing) {
  HeightGridOptions options;
  options.smoothing = smoothing;
  return FitHeightGrid(BoxScan(), options);
}

// The q-quantile of the values (NaN for none).
double Percentile(std::vector<double> v, double q) {
  if (v.empty()) return NAN;
  const size_t k = std::min(v.size() - 1, static_cast<size_t>(q * v.size()));
  std::nth_element(v.begin(), v.begin() + k, v.end());
  return v[k];
}

// |error| of the supported nodes against the box, by distance from its edge
// in half cells (the last bin: 3 cells and more); with `unmarked`, only the
// nodes the edge mask leaves for a height statistic.
struct ErrorProfile {
  static constexpr int kBins = 7;
  std::vector<double> bins[kBins];
  double P95(int from_bin) const {
    std::vector<double> all;
    for (int b = from_bin; b < kBins; ++b) all.insert(all.end(), bins[b].begin(), bins[b].end());
    return Percentile(all, 0.95);
  }
};
ErrorProfile BoxErrors(const HeightGrid& g, bool unmarked) {
  ErrorProfile e;
  for (int j = 0; j < g.rows(); ++j) {
    for (int i = 0; i < g.cols(); ++i) {
      if (!g.support.at<uint8_t>(j, i) || (unmarked && g.edges.at<uint8_t>(j, i))) continue;
      const double x = g.x0 + i * g.cell, y = g.y0 + j * g.cell, d = std::abs(BoxEdgeDistance(x, y)) / g.cell;
      e.bins[std::min(ErrorProfile::kBins - 1, static_cast<int>(2 * d))].push_back(std::abs(g.heights.at<float>(j, i) - Box(x, y)));
    }
  }
  return e;
}

// The box's height as a user measures it: the median inside, 2 cells or more from the edge, less the median of a ring 2–6 cells outside.
double BoxHeight(const HeightGrid& g) {
  std::vector<double> top, base;
  for (int j = 0; j < g.rows(); ++j) {
    for (int i = 0; i < g.cols(); ++i) {
      const double d = BoxEdgeDistance(g.x0 + i * g.cell, g.y0 + j * g.cell) / g.cell;
      if (d <= -2) top.push_back(g.heights.at<float>(j, i));
      if (d >= 2 && d <= 6) base.push_back(g.heights.at<float>(j, i));
    }
  }
  return Median(top) - Median(base);
}

TEST(HeightGrid, RobustSmoothingKeepsAStep) {
  const HeightGrid quadratic = FitBox(GridSmoothing::kQuadratic), robust = FitBox(GridSmoothing::kRobust);
  EXPECT_EQ(quadratic.solves, 1);
  EXPECT_GT(robust.solves, 1);
  const ErrorProfile q = BoxErrors(quadratic, false), r = BoxErrors(robust, false);
  ASSERT_GT(r.bins[ErrorProfile::kBins - 1].size(), 2000u);
  for (int b = 0; b < ErrorProfile::kBins; ++b) {
    std::printf("  ≥ %.1f cells from the edge: p95 |error| quadratic %.4f, robust %.4f mm\n", 0.5 * b, q.P95(b), r.P95(b));
  }
  // The quadratic term overshoots on both sides of the step and rings for several cells …
  EXPECT_GT(q.P95(4), 0.05);
  EXPECT_GT(q.P95(6), 0.004);
  // … the robust one stops smoothing across it: 2 cells or more away, the nodes are the surface.
  EXPECT_LT(r.P95(4), 0.02);
  EXPECT_LT(r.P95(4), 0.2 * q.P95(4));
  EXPECT_LT(r.P95(6), q.P95(6));
  const double q_height = BoxHeight(quadratic) - kBoxHeight, r_height = BoxHeight(robust) - kBoxHeight;
  std::printf("  box height error: quadratic %+.4f, robust %+.4f mm\n", q_height, r_height);
  EXPECT_LT(std::abs(r_height), 0.005);
  EXPECT_GT(std::abs(q_height), 4 * std::abs(r_height));
  // Next to the edge a node stays between the two levels it straddles.
  for (int b = 0; b < 2; ++b) {
    for (double e : r.bins[b]) EXPECT_LT(e, kBoxHeight + 0.1);
  }
}

TEST(HeightGrid, EdgeMaskMarksTheCellsThatStraddleTheStep) {
  const HeightGrid grid = FitBox(GridSmoothing::kRobust);
  ASSERT_EQ(grid.edges.size(), grid.heights.size());
  int near = 0, near_marked = 0, far = 0, far_marked = 0;
  for (int j = 0; j < grid.rows(); ++j) {
    for (int i = 0; i < grid.cols(); ++i) {
      if (!grid.support.at<uint8_t>(j, i)) continue;
      const double d = std::abs(BoxEdgeDistance(grid.x0 + i * grid.cell, grid.y0 + j * grid.cell)) / grid.cell;
      const bool marked = grid.edges.at<uint8_t>(j, i) != 0;
      if (d < 0.5) near_marked += marked, ++near;
      if (d >= 2) far_marked += marked, ++far;
    }
  }
  // Most nodes on the edge are marked (the rest lie where a cell holds the
  // points of one level only, at the rim of the shadow), few away from it.
  EXPECT_GT(near_marked, 0.7 * near);
  EXPECT_LT(far_marked, 0.02 * far);
  EXPECT_NEAR(grid.noise_mm, 0.02, 0.004);  // the points' own noise
  // What the mask leaves, a height statistic can use: from a cell of the edge on, the nodes are the surface.
  const ErrorProfile unmarked = BoxErrors(grid, true);
  EXPECT_LT(unmarked.P95(2), 0.02);
}

// RMS of the grid against f over the nodes 3 cells or more inside [0, side]².
template <typename Surface>
double Rms(const HeightGrid& g, Surface f, double side) {
  double sum = 0;
  int n = 0;
  for (int j = 0; j < g.rows(); ++j) {
    for (int i = 0; i < g.cols(); ++i) {
      const double x = g.x0 + i * g.cell, y = g.y0 + j * g.cell;
      if (x < 3 || y < 3 || x > side - 3 || y > side - 3) continue;
      sum += std::pow(g.heights.at<float>(j, i) - f(x, y), 2);
      ++n;
    }
  }
  return std::sqrt(sum / n);
}

// On smooth surfaces the robust grid is as accurate as the quadratic one, and marks no edges.
TEST(HeightGrid, PlaneAndSphereAreAsBeforeWithRobustSmoothing) {
  auto plane = [](double x, double y) { return 0.58 * y - 0.1 * x + 3.0; };
  auto sphere = [](double x, double y) { return std::sqrt(80.0 * 80.0 - (x - 30) * (x - 30) - (y - 30) * (y - 30)) - 70.0; };
  for (const bool is_plane : {true, false}) {
    SCOPED_TRACE(is_plane ? "plane" : "sphere");
    const std::vector<Eigen::Vector3d> points =
        is_plane ? ScanLines(plane, 60.0, 0.7, 0.01, 2) : ScanLines(sphere, 60.0, 0.7, 0.01, 3);
    HeightGridOptions options;
    options.smoothing = GridSmoothing::kQuadratic;
    const HeightGrid quadratic = FitHeightGrid(points, options);
    options.smoothing = GridSmoothing::kRobust;
    const HeightGrid robust = FitHeightGrid(points, options);
    const double q = is_plane ? Rms(quadratic, plane, 60) : Rms(quadratic, sphere, 60);
    const double r = is_plane ? Rms(robust, plane, 60) : Rms(robust, sphere, 60);
    EXPECT_LT(q, 0.005);
    EXPECT_LE(r, 1.05 * q);
    EXPECT_LT(cv::countNonZero(robust.edges), 0.01 * robust.edges.total());
  }
}

TEST(HeightGrid, SmoothingIsAnOptionByName) {
  EXPECT_EQ(GridSmoothingFromString("quadratic"), GridSmoothing::kQuadratic);
  EXPECT_EQ(GridSmoothingFromString("robust"), GridSmoothing::kRobust);
  EXPECT_STREQ(ToString(GridSmoothing::kRobust), "robust");
  try {
    GridSmoothingFromString("tv");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("grid smoothing must be quadratic or robust, got 'tv'"), std::string::npos) << e.what();
  }
  HeightGridOptions options;
  options.smoothing = static_cast<GridSmoothing>(7);
  EXPECT_THROW(options.Check(), Error);
  EXPECT_EQ(HeightGridOptions().smoothing, GridSmoothing::kRobust);
}

}  // namespace
}  // namespace monosl::surface
