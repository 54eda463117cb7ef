#include "monosl/slip/laser_line.h"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "monosl/core/statistics.h"
#include "monosl/stripe/extractor.h"

namespace monosl::slip {
namespace {

constexpr double kOnLinePx = 2.0;  // centres this close to the line belong to it …
constexpr double kAlongPx = 0.7;   // … when their piece's median distance from it is at most this
constexpr double kLooseSeed = 3.0;  // the first gathering about a seed widens both by this factor
constexpr int kMinLaserPoints = 20;
constexpr double kFaintShare = 0.35;  // of the upper-quartile intensity
constexpr int kRounds = 3;
constexpr int kOpeningPx = 15;  // wider than any focused laser line across

double DistanceFromLine(const Eigen::Vector2d& pixel, const PinholeCamera& camera, const ImageLine& line) {
  const auto u = camera.UndistortPixel(pixel);
  return u ? std::abs(line.homogeneous.dot(Eigen::Vector3d(u->x(), u->y(), 1))) : 1e9;
}

// The centres of the pieces that run along `line`, without the faint ones (the
// laser on the dark label is far noisier than the rest).
std::vector<Eigen::Vector2d> PixelsAlong(const stripe::StripeResult& stripes, const PinholeCamera& camera, const ImageLine& line,
                                         double widen) {
  std::vector<const stripe::StripePiece*> along;
  for (const stripe::StripePiece& piece : stripes.pieces) {
    std::vector<double> d;
    for (const stripe::StripePoint& p : piece.points) d.push_back(DistanceFromLine(p.pixel, camera, line));
    if (!d.empty() && Median(d) <= widen * kAlongPx) along.push_back(&piece);
  }
  std::vector<float> levels;
  for (const stripe::StripePiece* piece : along) {
    for (const stripe::StripePoint& p : piece->points) levels.push_back(p.intensity);
  }
  std::vector<Eigen::Vector2d> pixels;
  if (levels.empty()) return pixels;
  const double faint = kFaintShare * Percentile(std::move(levels), 0.75);
  for (const stripe::StripePiece* piece : along) {
    for (const stripe::StripePoint& p : piece->points) {
      if (p.intensity >= faint && DistanceFromLine(p.pixel, camera, line) < widen * kOnLinePx) pixels.push_back(p.pixel);
    }
  }
  return pixels;
}

// The face as it would look without the laser: an opening across the line
// removes anything as narrow as it and keeps the face's print and grain, which
// would otherwise tilt the line's profile and move its centres.
cv::Mat FaceWithoutLine(const cv::Mat& image, StripeDirection direction) {
  const cv::Size across = direction == StripeDirection::kDown ? cv::Size(kOpeningPx, 1) : cv::Size(1, kOpeningPx);
  cv::Mat face;
  cv::morphologyEx(image, face, cv::MORPH_OPEN, cv::getStructuringElement(cv::MORPH_RECT, across));
  return face;
}

}  // namespace

std::optional<LaserLine> FindLaserLine(const cv::Mat& image, const Sensor& sensor) {
  // The face is a model made from the frame, not a laser-off frame: subtracted as it is (BackgroundKind).
  stripe::StripeOptions options;
  options.background = stripe::BackgroundKind::kModel;
  const stripe::StripeExtractor extractor(options, &sensor);
  const stripe::StripeResult stripes = extractor.Extract(image, FaceWithoutLine(image, sensor.stripe_direction()));
  if (stripes.pieces.empty()) return std::nullopt;
  // The seed: the stripe decided to be the laser line (a chain that looks like a stripe), the
  // longest one when none is decided, else the longest piece. A grainy face makes many short
  // bright pieces; the laser line runs on.
  const stripe::StripeChain* chosen = nullptr;
  for (const stripe::StripeChain& c : stripes.chains) {
    const bool better = !chosen || (c.plane >= 0) > (chosen->plane >= 0) ||
                        ((c.plane >= 0) == (chosen->plane >= 0) && (c.group >= 0) > (chosen->group >= 0)) ||
                        ((c.plane >= 0) == (chosen->plane >= 0) && (c.group >= 0) == (chosen->group >= 0) && c.length_px > chosen->length_px);
    if (better) chosen = &c;
  }
  std::vector<Eigen::Vector2d> seed;
  if (chosen) {
    for (int k : chosen->pieces)
      for (const stripe::StripePoint& p : stripes.pieces[k].points) seed.push_back(p.pixel);
  } else {
    const auto longest = std::max_element(stripes.pieces.begin(), stripes.pieces.end(),
                                          [](const auto& a, const auto& b) { return a.points.size() < b.points.size(); });
    for (const stripe::StripePoint& p : longest->points) seed.push_back(p.pixel);
  }
  const PinholeCamera& camera = sensor.camera();
  const std::optional<ImageLine> seed_line = FitImageLine(seed, camera, 3.0, kMinLaserPoints);
  if (!seed_line) return std::nullopt;

  // The pieces that run along the line: bright specks of a grainy face next to
  // it are pieces too, but their centres wander off it. A short seed leaves the
  // line's angle loose, so the pieces are gathered again about each refit.
  LaserLine out;
  std::optional<ImageLine> line = seed_line;
  for (int round = 0; round < kRounds; ++round) {
    std::vector<Eigen::Vector2d> pixels = PixelsAlong(stripes, camera, *line, round == 0 ? kLooseSeed : 1.0);
    if (round > 1 && pixels.size() == out.pixels.size()) break;
    const std::optional<ImageLine> refit = FitImageLine(pixels, camera, 3.0, kMinLaserPoints);
    if (!refit) break;
    out.pixels = std::move(pixels);
    line = refit;
  }
  if (out.pixels.empty()) return std::nullopt;
  out.line = *line;
  return out;
}

}  // namespace monosl::slip
