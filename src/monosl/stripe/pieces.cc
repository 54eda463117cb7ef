#include "monosl/stripe/pieces.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "monosl/core/statistics.h"
#include "monosl/stripe/piece_ends.h"

namespace monosl::stripe {
namespace {

constexpr double kWidePiece = 2.5;  // pieces wider than this × the median piece width are dropped

// Polynomial fit of y(x) over a piece (thesis 5.3.2: "approximated to a higher polynomial").
void SmoothPiece(std::vector<Centre>* points, int degree) {
  const int n = static_cast<int>(points->size());
  if (n < 3 * (degree + 1)) return;
  const double x0 = points->front().x, span = std::max(1.0, points->back().x - x0);
  Eigen::MatrixXd a(n, degree + 1);
  Eigen::VectorXd b(n);
  for (int i = 0; i < n; ++i) {
    const double t = 2.0 * ((*points)[i].x - x0) / span - 1.0;
    double power = 1.0;
    for (int d = 0; d <= degree; ++d, power *= t) a(i, d) = power;
    b[i] = (*points)[i].y;
  }
  const Eigen::VectorXd c = a.colPivHouseholderQr().solve(b);
  const Eigen::VectorXd fitted = a * c;
  for (int i = 0; i < n; ++i) (*points)[i].y = fitted[i];
}

// Drops the centres within Steger's filter reach of an end inside the image.
void TrimNearEnds(std::vector<Centre>* points, const Eigen::Vector2d ends[2], double sigma, int width) {
  const double reach = 1.5 * sigma;
  const double low = ends[0].x() > -0.25 ? ends[0].x() + reach : -1e300;
  const double high = ends[1].x() < width - 0.75 ? ends[1].x() - reach : 1e300;
  points->erase(std::remove_if(points->begin(), points->end(), [&](const Centre& c) { return c.x < low || c.x > high; }),
                points->end());
}

double MeanWidth(const std::vector<Centre>& track) {
  double w = 0;
  for (const Centre& c : track) w += c.width;
  return w / track.size();
}

}  // namespace

std::vector<StripePiece> BuildPieces(const cv::Mat& signal, std::vector<std::vector<Centre>> tracks, double sigma,
                                     const StripeOptions& options) {
  tracks.erase(std::remove_if(tracks.begin(), tracks.end(),
                              [&](const std::vector<Centre>& t) {
                                return t.back().x - t.front().x + 1.0 < options.min_piece_length_px;
                              }),
               tracks.end());
  std::vector<double> widths;
  for (const auto& track : tracks) widths.push_back(MeanWidth(track));
  const double median_width = Median(widths);

  std::vector<StripePiece> pieces;
  for (auto& track : tracks) {
    StripePiece piece;
    double intensity = 0, saturated = 0;
    for (const Centre& c : track) {
      intensity += c.intensity;
      saturated += c.saturated;
    }
    piece.mean_intensity = intensity / track.size();
    piece.mean_width = MeanWidth(track);
    piece.saturated_fraction = saturated / track.size();
    if (piece.mean_width > kWidePiece * median_width + 0.5) continue;
    LocateEnds(signal, sigma, &track, piece.ends, piece.light_runs_on_px);
    if (options.estimator == Estimator::kSteger) TrimNearEnds(&track, piece.ends, sigma, signal.cols);
    if (track.size() < 2) continue;
    if (options.polynomial_degree > 0) SmoothPiece(&track, options.polynomial_degree);
    piece.points.reserve(track.size());
    for (const Centre& c : track) {
      StripePoint p;
      p.pixel = Eigen::Vector2d(c.x, c.y);
      p.intensity = c.intensity;
      p.width = c.width;
      p.saturated = c.saturated;
      piece.points.push_back(p);
    }
    pieces.push_back(std::move(piece));
  }
  std::sort(pieces.begin(), pieces.end(), [](const StripePiece& a, const StripePiece& b) {
    const double ya = a.points[a.points.size() / 2].pixel.y(), yb = b.points[b.points.size() / 2].pixel.y();
    if (std::abs(ya - yb) > 5.0) return ya < yb;
    return a.ends[0].x() < b.ends[0].x();
  });
  return pieces;
}

void PiecesToImage(const LaserSignal& signal, std::vector<StripePiece>* pieces) {
  for (StripePiece& piece : *pieces) {
    for (StripePoint& p : piece.points) {
      p.pixel = signal.ToImage(p.pixel.x(), p.pixel.y());
      p.width *= static_cast<float>(signal.scale);
    }
    for (Eigen::Vector2d& e : piece.ends) e = signal.ToImage(e.x(), e.y());
    for (float& run_on : piece.light_runs_on_px) run_on *= static_cast<float>(signal.scale);
    piece.mean_width *= signal.scale;
  }
}

}  // namespace monosl::stripe
