#include "monosl/surface/height_grid.h"

#include <Eigen/IterativeLinearSolvers>
#include <Eigen/SparseCholesky>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

#include "monosl/core/enum_names.h"
#include "monosl/core/error.h"
#include "monosl/core/option_check.h"
#include "monosl/core/statistics.h"
#include "monosl/surface/grid_system.h"

namespace monosl::surface {

const char* ToString(GridSmoothing smoothing) { return smoothing == GridSmoothing::kQuadratic ? "quadratic" : "robust"; }

GridSmoothing GridSmoothingFromString(const std::string& name) {
  return ValueNamed<GridSmoothing>({{GridSmoothing::kQuadratic, "quadratic"}, {GridSmoothing::kRobust, "robust"}}, "grid smoothing", name);
}

void HeightGridOptions::Check() const {
  const OptionCheck check("height grid options");
  // A cell beyond a metre spans more than any scan of the sensor: the grid's system has no smoothness left.
  check.Range("cell_mm", cell_mm, 0.001, 1000, "mm");
  check.Rule(stiffness > 0.0 && std::isfinite(stiffness), "stiffness", stiffness, "positive");
  check.Rule(margin_mm >= 0.0 && std::isfinite(margin_mm), "margin_mm", margin_mm, "≥ 0");
  check.Rule(smoothing == GridSmoothing::kQuadratic || smoothing == GridSmoothing::kRobust, "smoothing", "quadratic or robust");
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

// Huber's thresholds in robust σ of the residuals: rows within them are
// least squares, rows beyond pull with a bounded force. Both keep least
// squares to 2σ: the smoothness rows carry the surface's own curvature as
// well as noise, and a scan's points are not Gaussian (speckle): Huber's
// classic 1.345σ for the data rows (95 % efficiency on Gaussian noise)
// measured worse on rendered scans, on steps and on a sphere alike.
constexpr double kDataHuber = 2.0;
constexpr double kSmoothHuber = 2.0;
// A σ below this (mm) is noise-free input; it is not resolved further.
constexpr double kSigmaFloorMm = 1e-4;
// Reweighting converges linearly; each step goes this far beyond the
// reweighted solution (over-relaxation), which halves the solves it takes.
constexpr double kOverRelaxation = 1.5;
// Reweighting stops once kSettledShare of the nodes off the edges move by
// no more than this (mm), or this share of the points' noise σ if more,
// between solves … (the rest are nodes the points barely determine, in a
// sparse scan: they may wander by more without changing any height a user
// reads)
constexpr double kConvergedMm = 1e-3;
constexpr double kConvergedNoiseShare = 0.2;
constexpr double kSettledShare = 0.99;
// … or after this many solves.
constexpr int kMaxSolves = 12;
// A cell whose points lie farther from the surface (RMS) than this many σ of all points is an edge cell.
constexpr double kEdgeSigmas = 3.0;
// An edge node is held within the heights measured this many cells around it, widened by kEdgeSigmas·σ.
constexpr int kEdgeReachCells = 2;
// Nodes the points hardly touch this close to an edge cell (a step's shadow,
// a gap at its foot) are interpolated across the step, not measured.
constexpr int kUnmeasuredReachCells = 4;

// A robust σ is taken from at most this many values, spread evenly over
// them (points are in cell order, so over the grid): a median of millions of
// values costs as much as a solve, and its own error at this size, about
// 0.3 %, changes no height measured (with 20 000 values one node of a
// 5-cell box flipped across its step).
constexpr size_t kSigmaSample = 200000;

double HuberWeight(double residual, double threshold) {
  const double a = std::abs(residual);
  return a <= threshold ? 1.0 : threshold / a;
}

// Storage reused by every reweighting of one fit (see grid_system.h).
struct ReweightStorage {
  std::vector<double> residuals, along_x, along_y, sampled, sample;
  RowWeights weights;
  ConjugateGradientStorage solver;
};

// `values`, or at most kSigmaSample of them taken evenly, in *sample.
const std::vector<double>& EvenSample(const std::vector<double>& values, std::vector<double>* sample) {
  if (values.size() <= kSigmaSample) return values;
  const size_t stride = (values.size() + kSigmaSample - 1) / kSigmaSample;
  sample->clear();
  for (size_t k = 0; k < values.size(); k += stride) sample->push_back(values[k]);
  return *sample;
}

// Each point's height on the surface z less its measured height, in GridPoints' order.
void PointResiduals(const GridPoints& points, const GridGeometry& g, const Eigen::VectorXd& z, std::vector<double>* residuals) {
  InterpolatePoints(points, g, z, residuals);
  for (size_t k = 0; k < points.size(); ++k) (*residuals)[k] -= points.z[k];
}

// Huber weights for the data rows and the smoothness rows of the surface z,
// each family scaled by its own robust σ, re-estimated from z (the
// smoothness rows' over the nodes with data, so empty margins do not shrink it).
void RobustWeights(const GridPoints& points, const GridGeometry& g, const cv::Mat& support, const Eigen::VectorXd& z, ReweightStorage* storage) {
  RowWeights& w = storage->weights;
  std::vector<double>& residuals = storage->residuals;
  PointResiduals(points, g, z, &residuals);
  const double data_threshold = kDataHuber * std::max(kSigmaFloorMm, RobustSigma(EvenSample(residuals, &storage->sample)));
  w.points.resize(points.size());
  for (size_t k = 0; k < points.size(); ++k) w.points[k] = HuberWeight(residuals[k], data_threshold);
  std::vector<double>&along_x = storage->along_x, &along_y = storage->along_y, &sampled = storage->sampled;
  sampled.clear();
  SecondDifferences(z, g, &along_x, &along_y);
  for (int j = 1; j + 1 < g.ny; ++j) {
    const uint8_t* s = support.ptr<uint8_t>(j);
    for (int i = 1; i + 1 < g.nx; ++i) {
      if (!s[i]) continue;
      sampled.push_back(along_x[g.Node(i, j)]);
      sampled.push_back(along_y[g.Node(i, j)]);
    }
  }
  // A smoothness row's residual is the second difference itself, so its
  // scale is taken about zero, not about the median: on a curved surface the
  // median is the curvature, and rows that only carry it keep their weight.
  double smooth_scale = 0;
  if (!sampled.empty()) {
    const std::vector<double>& sample = EvenSample(sampled, &storage->sample);
    smooth_scale = std::max(RobustSigma(sample), RobustSigmaAboutZero(sample));
  }
  const double smooth_threshold = kSmoothHuber * std::max(kSigmaFloorMm, smooth_scale);
  w.along_x.resize(along_x.size());
  w.along_y.resize(along_y.size());
  for (size_t n = 0; n < along_x.size(); ++n) {
    w.along_x[n] = HuberWeight(along_x[n], smooth_threshold);
    w.along_y[n] = HuberWeight(along_y[n], smooth_threshold);
  }
}

// The relative residual a reweighted solve is taken to, or this share of
// the residual it starts from if larger: the next reweighting corrects what
// it leaves, so it need not be exact, and the last ones start close to the
// answer, so they end close to it.
constexpr double kReweightTolerance = 1e-6;
constexpr double kReweightStartShare = 1e-3;

// Solves reweighted systems, each from the last answer: conjugate gradients,
// which need few iterations for the local change a reweighting makes; the
// factorisation (its pattern analysed once) where they do not converge.
class Resolver {
 public:
  // Solves `system` from the heights in *z, into *z.
  void Solve(const NormalEquations& system, ConjugateGradientStorage* storage, Eigen::VectorXd* z) {
    if (!factorise_ && ConjugateGradients(system, kReweightTolerance, 1000, z, storage, kReweightStartShare)) return;
    factorise_ = true;  // a stiff system: factorise from now on
    const Eigen::SparseMatrix<double> lower = system.matrix.LowerTriangle();
    if (!analysed_) ldlt_.analyzePattern(lower);
    analysed_ = true;
    ldlt_.factorize(lower);
    if (ldlt_.info() != Eigen::Success) throw Error("height grid: the least-squares system could not be factorised");
    *z = ldlt_.solve(system.rhs);
  }

 private:
  bool factorise_ = false;
  bool analysed_ = false;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Lower> ldlt_;
};

// CV_8U, 255 on the nodes the points hardly touch: their bilinear weights
// sum to more than 0 and less than half a point.
cv::Mat BarelyTouchedNodes(const GridPoints& points, const GridGeometry& g) {
  cv::Mat weight = cv::Mat::zeros(g.ny, g.nx, CV_64F);
  ForEachCell(points, g, [&](int, int corner, int begin, int end) {
    double w[4] = {0};
    for (int k = begin; k < end; ++k) {
      const double fx = points.fx[k], fy = points.fy[k];
      w[0] += (1 - fx) * (1 - fy);
      w[1] += fx * (1 - fy);
      w[2] += (1 - fx) * fy;
      w[3] += fx * fy;
    }
    double* nodes = reinterpret_cast<double*>(weight.data) + corner;
    nodes[0] += w[0];
    nodes[1] += w[1];
    nodes[g.nx] += w[2];
    nodes[g.nx + 1] += w[3];
  });
  return (weight < 0.5) & (weight > 0);
}

// The edge nodes: the corners of cells whose points' RMS distance from the
// surface exceeds kEdgeSigmas·σ (σ the robust spread of all the points
// about it), and, within kUnmeasuredReachCells of those, the nodes the points
// barely touch (BarelyTouchedNodes): those are interpolated across the step,
// not measured.
cv::Mat EdgeNodes(const GridPoints& points, const GridGeometry& g, const Eigen::VectorXd& z, const cv::Mat& barely_touched,
                  ReweightStorage* storage, double* noise) {
  std::vector<double>& residuals = storage->residuals;
  PointResiduals(points, g, z, &residuals);
  *noise = residuals.empty() ? 0.0 : RobustSigma(EvenSample(residuals, &storage->sample));
  const double limit = kEdgeSigmas * std::max(kSigmaFloorMm, *noise);
  cv::Mat edges = cv::Mat::zeros(g.ny, g.nx, CV_8U);
  ForEachCell(points, g, [&](int, int corner, int begin, int end) {
    double sum2 = 0;
    for (int k = begin; k < end; ++k) sum2 += residuals[k] * residuals[k];
    if (sum2 <= limit * limit * (end - begin)) return;
    uint8_t* e = edges.data + corner;
    e[0] = e[1] = e[g.nx] = e[g.nx + 1] = 255;
  });
  cv::Mat near_edges;
  cv::dilate(edges, near_edges, cv::Mat::ones(2 * kUnmeasuredReachCells + 1, 2 * kUnmeasuredReachCells + 1, CV_8U));
  edges.setTo(255, near_edges & barely_touched);
  return edges;
}

// The lowest and highest height measured within kEdgeReachCells of each node (lo > hi: none).
void MeasuredRange(const GridPoints& points, const GridGeometry& g, std::vector<double>* lo, std::vector<double>* hi) {
  std::vector<double> cell_lo(g.Cells(), 1e300), cell_hi(g.Cells(), -1e300);
  ForEachCell(points, g, [&](int c, int, int begin, int end) {
    const auto [low, high] = std::minmax_element(points.z.begin() + begin, points.z.begin() + end);
    cell_lo[c] = *low;
    cell_hi[c] = *high;
  });
  lo->assign(g.Nodes(), 1e300);
  hi->assign(g.Nodes(), -1e300);
  for (int j = 0; j < g.ny; ++j) {
    for (int i = 0; i < g.nx; ++i) {
      const int n = g.Node(i, j);
      for (int cj = std::max(0, j - kEdgeReachCells); cj <= std::min(g.ny - 2, j + kEdgeReachCells - 1); ++cj) {
        for (int ci = std::max(0, i - kEdgeReachCells); ci <= std::min(g.nx - 2, i + kEdgeReachCells - 1); ++ci) {
          (*lo)[n] = std::min((*lo)[n], cell_lo[cj * g.CellsX() + ci]);
          (*hi)[n] = std::max((*hi)[n], cell_hi[cj * g.CellsX() + ci]);
        }
      }
    }
  }
}

// Iteratively reweighted least squares from the plain fit z: Huber weights
// from the last surface, a solve, over-relaxed; until the nodes off the
// edges settle. Least squares on the mixed heights of cells that straddle a
// step lets an edge node swing beyond both levels (nothing pins it once its
// smoothness rows give way); it is held within the heights measured around
// it instead. Edge nodes may flip between the levels they straddle and are
// not waited for. Returns the number of solves.
int Reweight(const GridPoints& points, const GridGeometry& g, double stiffness, double lambda, const cv::Mat& support,
             const cv::Mat& barely_touched, ReweightStorage* storage, Eigen::VectorXd* z) {
  std::vector<double> lo, hi;
  MeasuredRange(points, g, &lo, &hi);
  Resolver resolver;
  NormalEquations system{GridOperator(g), Eigen::VectorXd::Zero(g.Nodes()), lambda};
  Eigen::VectorXd next;
  int solves = 1;
  double relaxation = kOverRelaxation, last_moved = 1e300;
  std::vector<double> moves;
  while (solves < kMaxSolves) {
    RobustWeights(points, g, support, *z, storage);
    AssembleGrid(points, g, stiffness, lambda, storage->weights, &system);
    next = *z;
    resolver.Solve(system, &storage->solver, &next);
    next = *z + relaxation * (next - *z);
    ++solves;
    double noise = 0;
    const cv::Mat edges = EdgeNodes(points, g, next, barely_touched, storage, &noise);
    const double margin = kEdgeSigmas * std::max(kSigmaFloorMm, noise);
    moves.clear();
    for (int n = 0; n < next.size(); ++n) {
      if (edges.data[n] && lo[n] <= hi[n]) next[n] = std::clamp(next[n], lo[n] - margin, hi[n] + margin);
      if (support.data[n] && !edges.data[n]) moves.push_back(std::abs(next[n] - (*z)[n]));
    }
    z->swap(next);
    const double moved = moves.empty() ? 0.0 : Percentile(moves, kSettledShare);
    if (moved <= std::max(kConvergedMm, kConvergedNoiseShare * noise)) break;
    // Over-relaxation that overshoots makes the weights oscillate: plain steps from then on.
    if (moved > last_moved) relaxation = 1.0;
    last_moved = moved;
  }
  return solves;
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
  grid.smoothing = options.smoothing;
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
  const GridPoints located = LocatePoints(points, geometry);
  grid.support = cv::Mat::zeros(ny, nx, CV_8U);
  ForEachCell(located, geometry, [&](int, int corner, int, int) {
    uint8_t* s = grid.support.data + corner;
    s[0] = s[1] = s[nx] = s[nx + 1] = 255;
  });
  // Mostly covered grids (a dense scan) go coarse to fine; sparse ones are factorised.
  constexpr double kCoveredShare = 0.9;
  const bool direct = options.always_factorise || cv::countNonZero(grid.support) < kCoveredShare * grid.support.total();
  double lambda = 0;
  Eigen::VectorXd z = SolveGrid(points, located, geometry, options.stiffness, direct, &lambda);
  const cv::Mat barely_touched = BarelyTouchedNodes(located, geometry);
  ReweightStorage storage;
  grid.solves = options.smoothing == GridSmoothing::kRobust
                    ? Reweight(located, geometry, options.stiffness, lambda, grid.support, barely_touched, &storage, &z)
                    : 1;
  grid.heights = cv::Mat(ny, nx, CV_32F);
  for (int n = 0; n < geometry.Nodes(); ++n) grid.heights.at<float>(n / nx, n % nx) = static_cast<float>(z[n]);
  grid.edges = EdgeNodes(located, geometry, z, barely_touched, &storage, &grid.noise_mm);
  return grid;
}

}  // namespace monosl::surface
