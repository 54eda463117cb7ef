#include "monosl/slip/laser_line.h"

#include <algorithm>
#include <cmath>

#include "monosl/stripe/extractor.h"

namespace monosl::slip {
namespace {

constexpr double kOnLinePx = 2.0;  // centres this close to the seed line belong to it
constexpr int kMinLaserPoints = 20;
constexpr double kFaintShare = 0.35;  // of the upper-quartile intensity

}  // namespace

std::optional<LaserLine> FindLaserLine(const cv::Mat& image, const Sensor& sensor) {
  const stripe::StripeExtractor extractor({}, &sensor);
  const stripe::StripeResult stripes = extractor.Extract(image);
  if (stripes.pieces.empty()) return std::nullopt;
  const auto longest = std::max_element(stripes.pieces.begin(), stripes.pieces.end(),
                                        [](const auto& a, const auto& b) { return a.points.size() < b.points.size(); });
  std::vector<Eigen::Vector2d> seed;
  for (const stripe::StripePoint& p : longest->points) seed.push_back(p.pixel);
  const PinholeCamera& camera = sensor.camera();
  const std::optional<ImageLine> seed_line = FitImageLine(seed, camera, 3.0, kMinLaserPoints);
  if (!seed_line) return std::nullopt;

  // Faint centres (the laser on the dark label) are far noisier than the
  // rest and are left out when there are enough bright ones.
  std::vector<float> levels;
  for (const stripe::StripePiece& piece : stripes.pieces) {
    for (const stripe::StripePoint& p : piece.points) levels.push_back(p.intensity);
  }
  std::nth_element(levels.begin(), levels.begin() + levels.size() * 3 / 4, levels.end());
  const double faint = kFaintShare * levels[levels.size() * 3 / 4];
  LaserLine out;
  for (const stripe::StripePiece& piece : stripes.pieces) {
    for (const stripe::StripePoint& p : piece.points) {
      if (p.intensity < faint) continue;
      const auto u = camera.UndistortPixel(p.pixel);
      if (u && std::abs(seed_line->homogeneous.dot(Eigen::Vector3d(u->x(), u->y(), 1))) < kOnLinePx) out.pixels.push_back(p.pixel);
    }
  }
  const std::optional<ImageLine> line = FitImageLine(out.pixels, camera, 3.0, kMinLaserPoints);
  if (!line) return std::nullopt;
  out.line = *line;
  return out;
}

}  // namespace monosl::slip
