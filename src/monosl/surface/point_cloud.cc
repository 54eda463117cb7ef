#include "monosl/surface/point_cloud.h"

#include <cmath>

#include "monosl/core/units.h"
#include "monosl/triangulate/triangulate.h"

namespace monosl::surface {

std::vector<CloudPoint> StripeCloud(const Sensor& sensor, const stripe::StripeResult& stripes, int frame,
                                    double min_angle_deg) {
  const Triangulator triangulator(sensor);
  const double min_angle = min_angle_deg * kRadPerDeg;
  std::vector<CloudPoint> cloud;
  for (const stripe::StripePiece& piece : stripes.pieces) {
    if (piece.plane < 0) continue;
    for (const stripe::StripePoint& p : piece.points) {
      const TriangulatedPoint t = triangulator.Triangulate(p.pixel, piece.plane);
      if (!t.ok || t.ray_plane_angle_rad < min_angle) continue;
      cloud.push_back({t.laser, piece.plane, p.intensity, frame});
    }
  }
  return cloud;
}

void AddToCloud(const std::vector<CloudPoint>& frame_points, const Eigen::Isometry3d& world_from_laser,
                std::vector<CloudPoint>* fused) {
  for (CloudPoint p : frame_points) {
    p.position = world_from_laser * p.position;
    fused->push_back(p);
  }
}

}  // namespace monosl::surface
