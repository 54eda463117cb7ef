#pragma once

#include <Eigen/Geometry>
#include <string>

#include "monosl/sim/scene.h"

namespace monosl::sim {

// The pose of a specimen in the laser frame. Specimen axes: u across the
// joint (along laser X when untilted), v along the joint, w the surface
// normal towards the sensor (−Z). Tilts turn the specimen about laser X and
// Y, spin turns it about its own normal (a joint not perpendicular to the
// stripes). The specimen origin lies at (offset_x, offset_y, distance).
struct SpecimenPlacement {
  double distance_mm = 220.0;
  double tilt_x_deg = 0.0;
  double tilt_y_deg = 0.0;
  double spin_deg = 0.0;
  double offset_x_mm = 0.0;
  double offset_y_mm = 0.0;
  Eigen::Isometry3d LaserFromSpecimen() const;
};

// A flat face of a specimen: the top at height w = `height` over u0…u1,
// |v| ≤ length/2, with optional rounded edges (quarter cylinders of the
// given radii) and side walls falling `wall_depth` below the top at each end.
struct FlatFace {
  std::string name;
  double u0 = 0.0, u1 = 10.0;
  double height = 0.0;
  double length = 100.0;
  double radius_left = 0.0, radius_right = 0.0;
  double wall_depth = 3.0;  // 0 = no walls
  Material material;
};
void AddFlatFace(Scene* scene, const Eigen::Isometry3d& world_from_specimen, const FlatFace& face);

// A rectangle in the specimen's (u, v) plane at height w.
void AddSpecimenRectangle(Scene* scene, const Eigen::Isometry3d& world_from_specimen, const std::string& name,
                          double u0, double u1, double v0, double v1, double w, const Material& material);

// Matte or glossy paint; `texture` > 0 adds a noise texture of that relative
// albedo variation with 3 mm features (grain, dirt, print).
Material Paint(double albedo, double specular = 0.0, double texture = 0.0);

}  // namespace monosl::sim
