#include "monosl/sim/specimen.h"

#include <cmath>

#include "monosl/core/geometry.h"
#include "monosl/core/units.h"

namespace monosl::sim {
Eigen::Isometry3d SpecimenPlacement::LaserFromSpecimen() const {
  Eigen::Matrix3d facing;  // u → X, v → −Y, w → −Z
  facing << 1, 0, 0, 0, -1, 0, 0, 0, -1;
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = (Eigen::AngleAxisd(tilt_x_deg * kRadPerDeg, Eigen::Vector3d::UnitX()) *
                Eigen::AngleAxisd(tilt_y_deg * kRadPerDeg, Eigen::Vector3d::UnitY()))
                   .toRotationMatrix() *
               facing * Eigen::AngleAxisd(spin_deg * kRadPerDeg, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  t.translation() = Eigen::Vector3d(offset_x_mm, offset_y_mm, distance_mm);
  return t;
}

void AddSpecimenRectangle(Scene* scene, const Eigen::Isometry3d& world_from_specimen, const std::string& name,
                          double u0, double u1, double v0, double v1, double w, const Material& material) {
  const Eigen::Isometry3d pose = world_from_specimen * Eigen::Translation3d(0.5 * (u0 + u1), 0.5 * (v0 + v1), w);
  scene->primitives.push_back(Primitive::Rectangle(name, pose, u1 - u0, v1 - v0, material));
}

void AddFlatFace(Scene* scene, const Eigen::Isometry3d& world_from_specimen, const FlatFace& f) {
  const Eigen::Vector3d u = Eigen::Vector3d::UnitX(), v = Eigen::Vector3d::UnitY(), w = Eigen::Vector3d::UnitZ();
  const double half = 0.5 * f.length;
  AddSpecimenRectangle(scene, world_from_specimen, f.name + "_top", f.u0 + f.radius_left, f.u1 - f.radius_right, -half,
                       half, f.height, f.material);
  // Rounded edges: cylinders along v; their local y is −u, so φ = atan2(−u, w).
  if (f.radius_left > 0.0) {
    const Eigen::Vector3d centre(f.u0 + f.radius_left, 0.0, f.height - f.radius_left);
    scene->primitives.push_back(Primitive::Cylinder(f.name + "_edge_left", world_from_specimen * PoseFromColumns(v, -u, w, centre),
                                                    f.radius_left, f.length, 0.0, M_PI / 2, f.material));
  }
  if (f.radius_right > 0.0) {
    const Eigen::Vector3d centre(f.u1 - f.radius_right, 0.0, f.height - f.radius_right);
    scene->primitives.push_back(Primitive::Cylinder(f.name + "_edge_right", world_from_specimen * PoseFromColumns(v, -u, w, centre),
                                                    f.radius_right, f.length, -M_PI / 2, 0.0, f.material));
  }
  if (f.wall_depth > 0.0) {
    const double left_top = f.height - f.radius_left, right_top = f.height - f.radius_right;
    const double bottom = f.height - f.wall_depth;
    if (left_top > bottom) {
      const Eigen::Vector3d centre(f.u0, 0.0, 0.5 * (left_top + bottom));
      scene->primitives.push_back(Primitive::Rectangle(f.name + "_wall_left", world_from_specimen * PoseFromColumns(v, -w, -u, centre),
                                                       f.length, left_top - bottom, f.material));
    }
    if (right_top > bottom) {
      const Eigen::Vector3d centre(f.u1, 0.0, 0.5 * (right_top + bottom));
      scene->primitives.push_back(Primitive::Rectangle(f.name + "_wall_right", world_from_specimen * PoseFromColumns(v, w, u, centre),
                                                       f.length, right_top - bottom, f.material));
    }
  }
}

Material Paint(double albedo, double specular, double texture) {
  Material m;
  m.albedo = Eigen::Vector3d::Constant(albedo);
  m.specular = specular;
  if (texture > 0.0) {
    m.texture.kind = Texture::Kind::kNoise;
    m.texture.amplitude = texture;
    m.texture.scale_mm = 3.0;
  }
  return m;
}

}  // namespace monosl::sim
