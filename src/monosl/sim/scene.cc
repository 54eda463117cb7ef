#include "monosl/sim/scene.h"

#include <algorithm>
#include <cmath>

#include "monosl/core/error.h"
#include "monosl/sim/random.h"

namespace monosl::sim {

Primitive Primitive::Rectangle(std::string name, const Eigen::Isometry3d& pose, double width, double height, Material m) {
  Primitive p;
  p.kind = Kind::kRectangle;
  p.name = std::move(name);
  p.world_from_local = pose;
  p.size = Eigen::Vector3d(width, height, 0.0);
  p.material = m;
  return p;
}

Primitive Primitive::Box(std::string name, const Eigen::Isometry3d& pose, const Eigen::Vector3d& size, Material m) {
  Primitive p;
  p.kind = Kind::kBox;
  p.name = std::move(name);
  p.world_from_local = pose;
  p.size = size;
  p.material = m;
  return p;
}

Primitive Primitive::Cylinder(std::string name, const Eigen::Isometry3d& pose, double radius, double length,
                              double angle_from, double angle_to, Material m) {
  Primitive p;
  p.kind = Kind::kCylinder;
  p.name = std::move(name);
  p.world_from_local = pose;
  p.radius = radius;
  p.length = length;
  p.angle_from = angle_from;
  p.angle_to = angle_to;
  p.material = m;
  return p;
}

Primitive Primitive::Sphere(std::string name, const Eigen::Vector3d& centre, double radius, Material m) {
  Primitive p;
  p.kind = Kind::kSphere;
  p.name = std::move(name);
  p.world_from_local = Eigen::Isometry3d(Eigen::Translation3d(centre));
  p.radius = radius;
  p.material = m;
  return p;
}

Primitive Primitive::HeightField(std::string name, const Eigen::Isometry3d& pose, cv::Mat heights, double cell,
                                 Material m) {
  if (heights.empty() || heights.rows < 2 || heights.cols < 2) throw Error("height field '" + name + "' needs at least 2×2 heights");
  if (!(cell > 0.0)) throw Error("height field '" + name + "': cell must be positive");
  Primitive p;
  p.kind = Kind::kHeightField;
  p.name = std::move(name);
  p.world_from_local = pose;
  heights.convertTo(p.heights, CV_64F);
  p.cell = cell;
  p.material = m;
  return p;
}

const Primitive* Scene::Find(const std::string& name) const {
  for (const Primitive& p : primitives) {
    if (p.name == name) return &p;
  }
  return nullptr;
}

namespace {

// Smooth value noise in [-1, 1] at (x, y) in lattice units.
double ValueNoise(double x, double y, uint64_t seed) {
  const double fx = std::floor(x), fy = std::floor(y);
  const int64_t ix = static_cast<int64_t>(fx), iy = static_cast<int64_t>(fy);
  double tx = x - fx, ty = y - fy;
  tx = tx * tx * (3 - 2 * tx);
  ty = ty * ty * (3 - 2 * ty);
  const double a = HashToUnit(ix, iy, seed), b = HashToUnit(ix + 1, iy, seed);
  const double c = HashToUnit(ix, iy + 1, seed), d = HashToUnit(ix + 1, iy + 1, seed);
  return 2.0 * ((1 - ty) * ((1 - tx) * a + tx * b) + ty * ((1 - tx) * c + tx * d)) - 1.0;
}

}  // namespace

namespace {

Eigen::Vector3d PatternAt(const Material& m, const Eigen::Vector2d& uv) {
  const Texture& t = m.texture;
  switch (t.kind) {
    case Texture::Kind::kNone:
      return m.albedo;
    case Texture::Kind::kChecker: {
      const Eigen::Vector2d q = uv - t.origin;
      if ((t.size.x() > 0 && (q.x() < 0 || q.x() >= t.size.x())) || (t.size.y() > 0 && (q.y() < 0 || q.y() >= t.size.y()))) {
        return m.albedo;  // outside the board: the base colour (the board's margin)
      }
      const int64_t i = static_cast<int64_t>(std::floor(q.x() / t.square_mm));
      const int64_t j = static_cast<int64_t>(std::floor(q.y() / t.square_mm));
      return ((i + j) & 1) ? m.albedo : t.albedo2;
    }
    case Texture::Kind::kRectangle: {
      const Eigen::Vector2d q = uv - t.origin;
      const bool inside = q.x() >= 0 && q.y() >= 0 && q.x() < t.size.x() && q.y() < t.size.y();
      return inside ? t.albedo2 : m.albedo;
    }
    case Texture::Kind::kCircles: {
      const Eigen::Vector2d q = uv - t.origin;
      const double i = std::clamp(std::round(q.x() / t.square_mm), 0.0, std::round(t.size.x() / t.square_mm));
      const double j = std::clamp(std::round(q.y() / t.square_mm), 0.0, std::round(t.size.y() / t.square_mm));
      return (q - Eigen::Vector2d(i, j) * t.square_mm).norm() <= t.radius_mm ? t.albedo2 : m.albedo;
    }
    case Texture::Kind::kNoise: {
      const double n = ValueNoise(uv.x() / t.scale_mm, uv.y() / t.scale_mm, t.seed);
      return (m.albedo * (1.0 + t.amplitude * n)).cwiseMax(0.0).cwiseMin(1.0);
    }
  }
  return m.albedo;
}

}  // namespace

Eigen::Vector3d AlbedoAt(const Material& m, const Eigen::Vector2d& uv) {
  const Eigen::Vector3d albedo = PatternAt(m, uv);
  const Texture& t = m.texture;
  if (t.grain <= 0.0) return albedo;
  // An independent noise field (seed offset) so that grain over a noise texture is not the same noise.
  const double n = ValueNoise(uv.x() / t.scale_mm, uv.y() / t.scale_mm, t.seed + 7919);
  return (albedo * (1.0 + t.grain * n)).cwiseMax(0.0).cwiseMin(1.0);
}

}  // namespace monosl::sim
