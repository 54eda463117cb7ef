#include "monosl/slip/laser_line.h"

#include <algorithm>
#include <cmath>

#include "monosl/core/statistics.h"
#include "monosl/stripe/extractor.h"

namespace monosl::slip {
namespace {

constexpr double kOnLinePx = 2.0;  // centres this close to the seed line belong to it …
constexpr double kAlongPx = 0.7;   // … when their piece's median distance from it is at most this
constexpr int kMinLaserPoints = 20;
constexpr double kFaintShare = 0.35;  // of the upper-quartile intensity

}  // namespace

std::optional<LaserLine> FindLaserLine(const cv::Mat& image, const Sensor& sensor) {
  const stripe::StripeExtractor extractor({}, &sensor);
  const stripe::StripeResult stripes = extractor.Extract(image);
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

  // The pieces that run along the seed line: bright specks of a grainy face
  // next to the line are pieces too, but their centres wander off it.
  auto distance = [&](const Eigen::Vector2d& pixel) {
    const auto u = camera.UndistortPixel(pixel);
    return u ? std::abs(seed_line->homogeneous.dot(Eigen::Vector3d(u->x(), u->y(), 1))) : 1e9;
  };
  std::vector<const stripe::StripePiece*> along;
  for (const stripe::StripePiece& piece : stripes.pieces) {
    std::vector<double> d;
    for (const stripe::StripePoint& p : piece.points) d.push_back(distance(p.pixel));
    if (!d.empty() && Median(d) <= kAlongPx) along.push_back(&piece);
  }
  // Faint centres (the laser on the dark label) are far noisier than the
  // rest and are left out when there are enough bright ones.
  std::vector<float> levels;
  for (const stripe::StripePiece* piece : along) {
    for (const stripe::StripePoint& p : piece->points) levels.push_back(p.intensity);
  }
  if (levels.empty()) return std::nullopt;
  std::nth_element(levels.begin(), levels.begin() + levels.size() * 3 / 4, levels.end());
  const double faint = kFaintShare * levels[levels.size() * 3 / 4];
  LaserLine out;
  for (const stripe::StripePiece* piece : along) {
    for (const stripe::StripePoint& p : piece->points) {
      if (p.intensity >= faint && distance(p.pixel) < kOnLinePx) out.pixels.push_back(p.pixel);
    }
  }
  const std::optional<ImageLine> line = FitImageLine(out.pixels, camera, 3.0, kMinLaserPoints);
  if (!line) return std::nullopt;
  out.line = *line;
  return out;
}

}  // namespace monosl::slip
