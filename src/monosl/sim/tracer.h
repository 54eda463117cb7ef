#pragma once

#include <Eigen/Core>
#include <vector>

#include "monosl/sim/scene.h"

namespace monosl::sim {

// A scene prepared for ray casting: each primitive's inverse pose and world
// bounds computed once.
class Tracer {
 public:
  explicit Tracer(const Scene& scene);

  const Scene& scene() const { return scene_; }
  size_t size() const { return placed_.size(); }

  // Nearest hit along a ray (unit direction) among all primitives, or among
  // `candidates` (indices) when given.
  bool Trace(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction, double t_min, double t_max, Hit* hit,
             const std::vector<int>* candidates = nullptr) const;
  // True if anything lies on the ray within (t_min, t_max).
  bool Occluded(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction, double t_min, double t_max) const;

  // Primitives whose bounds may be seen through a cone of rays from `origin`
  // whose normalised coordinates (x/z, y/z) in `camera_from_world`'s frame
  // lie in [lo, hi]. Conservative.
  std::vector<int> CandidatesInView(const Eigen::Isometry3d& camera_from_world, const Eigen::Vector2d& lo,
                                    const Eigen::Vector2d& hi) const;

 private:
  struct Placed {
    const Primitive* primitive;
    Eigen::Matrix3d local_from_world_r;
    Eigen::Vector3d local_from_world_t;
    Eigen::Vector3d lo, hi;  // world bounds
  };
  bool IntersectPlaced(const Placed& p, const Eigen::Vector3d& origin, const Eigen::Vector3d& direction, double t_min,
                       double t_max, Hit* hit) const;

  const Scene& scene_;
  std::vector<Placed> placed_;
  friend bool Intersect(const Primitive&, const Eigen::Vector3d&, const Eigen::Vector3d&, double, double, Hit*);
};

}  // namespace monosl::sim
