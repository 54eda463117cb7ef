#include "monosl/calib/laser_lines.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

namespace monosl::calib {
namespace {

constexpr double kCollinearPx = 2.5;  // a piece joins a line when its points lie this close to it

struct Group {
  std::vector<Eigen::Vector2d> pixels, undistorted;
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
  // Longest pieces first: they fix the lines the short ones join.
  std::vector<const stripe::StripePiece*> pieces;
  for (const auto& p : stripes.pieces) pieces.push_back(&p);
  std::sort(pieces.begin(), pieces.end(), [](auto a, auto b) { return a->points.size() > b->points.size(); });
  std::vector<Group> groups;
  for (const stripe::StripePiece* piece : pieces) {
    std::vector<Eigen::Vector2d> pixels, undistorted;
    for (const auto& s : piece->points) {
      const auto u = camera.UndistortPixel(s.pixel);
      if (!u) continue;
      pixels.push_back(s.pixel);
      undistorted.push_back(*u);
    }
    if (undistorted.size() < 3) continue;
    Group* home = nullptr;
    for (Group& g : groups) {
      if (g.undistorted.size() < 10) continue;
      double worst = 0;
      for (size_t i = 0; i < undistorted.size(); i += std::max<size_t>(1, undistorted.size() / 10)) worst = std::max(worst, g.Distance(undistorted[i]));
      if (worst < kCollinearPx) {
        home = &g;
        break;
      }
    }
    if (!home) {
      groups.emplace_back();
      home = &groups.back();
    }
    home->pixels.insert(home->pixels.end(), pixels.begin(), pixels.end());
    home->undistorted.insert(home->undistorted.end(), undistorted.begin(), undistorted.end());
    home->Fit();
  }
  const bool across = stripes.direction == StripeDirection::kAcross;
  const Eigen::Vector2d centre(camera.cx(), camera.cy());
  std::vector<LineGroup> out;
  for (const Group& g : groups) {
    if (static_cast<int>(g.pixels.size()) < min_points) continue;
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
