#include "monosl/calib/laser_lines.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "monosl/core/statistics.h"

namespace monosl::calib {
namespace {

constexpr double kCollinearPx = 2.5;    // a piece joins a line when its points lie this close to it …
constexpr double kDirectionSlack = 0.02; // … plus this share of the distance the line is carried to reach it
constexpr double kFaintShare = 0.4;      // lines fainter than this share of the brightest are not laser lines

struct Group {
  std::vector<Eigen::Vector2d> pixels, undistorted;
  double light = 0;  // summed stripe intensity
  Eigen::Vector2d point{0, 0}, direction{1, 0};  // the fitted line (undistorted pixels)
  void Fit() {
    Eigen::Vector2d mean = Eigen::Vector2d::Zero();
    for (const auto& p : undistorted) mean += p;
    mean /= static_cast<double>(undistorted.size());
    Eigen::Matrix2d scatter = Eigen::Matrix2d::Zero();
    for (const auto& p : undistorted) scatter += (p - mean) * (p - mean).transpose();
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eigen(scatter);
    point = mean;
    direction = eigen.eigenvectors().col(1);
  }
  double Distance(const Eigen::Vector2d& p) const {
    const Eigen::Vector2d d = p - point;
    return std::abs(d.x() * direction.y() - d.y() * direction.x());
  }
};

}  // namespace

std::vector<LineGroup> GroupLaserLines(const stripe::StripeResult& stripes, const PinholeCamera& camera, int min_points) {
  const bool along_x = stripes.direction == StripeDirection::kAcross;
  // Pieces in the order they come along the stripes, so each line grows
  // from its neighbours and is never extrapolated far.
  std::vector<const stripe::StripePiece*> pieces;
  for (const auto& p : stripes.pieces) pieces.push_back(&p);
  auto start_of = [&](const stripe::StripePiece* p) { return along_x ? p->ends[0].x() : p->ends[0].y(); };
  std::sort(pieces.begin(), pieces.end(), [&](auto a, auto b) { return start_of(a) < start_of(b); });
  std::vector<Group> groups;
  std::vector<double> group_end;  // how far along the stripes each group reaches
  for (const stripe::StripePiece* piece : pieces) {
    std::vector<Eigen::Vector2d> pixels, undistorted;
    for (const auto& s : piece->points) {
      const auto u = camera.UndistortPixel(s.pixel);
      if (!u) continue;
      pixels.push_back(s.pixel);
      undistorted.push_back(*u);
    }
    if (undistorted.size() < 3) continue;
    int home = -1;
    double best = 1e300;
    for (size_t g = 0; g < groups.size(); ++g) {
      const double reach = std::max(0.0, start_of(piece) - group_end[g]);
      std::vector<double> d;
      for (size_t i = 0; i < undistorted.size(); i += std::max<size_t>(1, undistorted.size() / 10)) d.push_back(groups[g].Distance(undistorted[i]));
      const double distance = Median(std::move(d));
      const double tolerance = kCollinearPx + kDirectionSlack * reach;
      if (distance < tolerance && distance < best) {
        best = distance;
        home = static_cast<int>(g);
      }
    }
    if (home < 0) {
      groups.emplace_back();
      group_end.push_back(-1e300);
      home = static_cast<int>(groups.size()) - 1;
    }
    Group& g = groups[home];
    g.light += piece->mean_intensity * pixels.size();
    g.pixels.insert(g.pixels.end(), pixels.begin(), pixels.end());
    g.undistorted.insert(g.undistorted.end(), undistorted.begin(), undistorted.end());
    g.Fit();
    group_end[home] = std::max(group_end[home], along_x ? piece->ends[1].x() : piece->ends[1].y());
  }
  const bool across = along_x;
  const Eigen::Vector2d centre(camera.cx(), camera.cy());
  // A laser line is far brighter than the plain target under room light;
  // what is much fainter than the brightest line is the target itself.
  double brightest = 0;
  for (const Group& g : groups) brightest = std::max(brightest, g.light / std::max<size_t>(1, g.pixels.size()));
  std::vector<LineGroup> out;
  for (const Group& g : groups) {
    if (static_cast<int>(g.pixels.size()) < min_points) continue;
    if (g.light / g.pixels.size() < kFaintShare * brightest) continue;
    LineGroup line;
    line.pixels = g.pixels;
    // Where the line crosses the image's central column (or row).
    const double t = across ? (centre.x() - g.point.x()) / (std::abs(g.direction.x()) > 1e-9 ? g.direction.x() : 1e-9)
                            : (centre.y() - g.point.y()) / (std::abs(g.direction.y()) > 1e-9 ? g.direction.y() : 1e-9);
    const Eigen::Vector2d at = g.point + t * g.direction;
    line.across = across ? at.y() : at.x();
    out.push_back(line);
  }
  std::sort(out.begin(), out.end(), [](const LineGroup& a, const LineGroup& b) { return a.across < b.across; });
  return out;
}

}  // namespace monosl::calib
