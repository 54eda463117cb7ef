#pragma once

// A clear coat over a diffuse base, as on car paint: a weak mirror whose
// reflectance rises toward grazing angles (Schlick's approximation of
// Fresnel's equations), with
//   - a highlight of the laser where the surface normal nears the bisector
//     of laser and camera (a normalised Blinn-Phong lobe);
//   - the room's lights mirrored in it: bands that are the same with the
//     laser on and off;
//   - one mirror bounce of the laser's sheets off its flat parts (rectangle
//     primitives): where the mirrored sheet lands, a ghost line appears.
// Radiances are in the renderer's units, where a diffuse surface of albedo
// a lit by irradiance E shows a·E·cos θᵢ (π times the BRDF).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

#include "monosl/core/plane.h"
#include "monosl/sim/scene.h"
#include "monosl/sim/tracer.h"

namespace monosl::sim {

// F(cos θ) = F0 + (1 − F0)(1 − cos θ)⁵.
double SchlickReflectance(double f0, double cos_theta);

// The coat's highlight, as a factor of the irradiance E facing the light:
// F(v·h) · (e + 8)/8 · (n·h)^e · (n·l), with h the bisector of the unit
// vectors to the light l and to the viewer v, e the coat's exponent.
double CoatHighlight(const Material& material, const Eigen::Vector3d& normal, const Eigen::Vector3d& to_light,
                     const Eigen::Vector3d& to_viewer);

// The share of light that passes the coat into the base and back out:
// (1 − F(cos θᵢ))(1 − F(cos θₒ)); 1 without a coat.
double CoatTransmission(const Material& material, double cos_in, double cos_out);

// The radiance of the scene's room lights mirrored in a coat at `point`,
// seen along the ray reflected about `normal` from the unit view direction
// `view_direction` (camera to point), including the coat's reflectance.
double MirroredRoomLights(const Scene& scene, const Tracer& tracer, const Material& material, const Eigen::Vector3d& point,
                          const Eigen::Vector3d& normal, const Eigen::Vector3d& view_direction);

// A flat coated primitive as a mirror of the laser: the emitter and the
// sheets reflected in its plane. A point lit by the mirror is lit as by a
// laser at `emitter` with these sheets, through the mirror's outline.
struct LaserMirror {
  int primitive = -1;
  Plane plane;
  Eigen::Vector3d emitter{0, 0, 0};
  Eigen::Vector3d x_axis{1, 0, 0};
  std::vector<Plane> sheets;
  Eigen::Isometry3d local_from_world = Eigen::Isometry3d::Identity();  // the rectangle's own frame …
  Eigen::Vector2d half_size{0, 0};                                      // … and its half extents there
};

// The mirrors of every coated rectangle of the scene that faces the emitter.
std::vector<LaserMirror> LaserMirrors(const Scene& scene, const Eigen::Vector3d& emitter, const Eigen::Vector3d& x_axis,
                                      const std::vector<Plane>& sheets);

// Where the light from `mirror`'s emitter to `point` meets the mirror, if it
// does within the primitive's outline and `point` lies in front of it.
bool MirrorPoint(const LaserMirror& mirror, const Eigen::Vector3d& point, Eigen::Vector3d* on_mirror);

}  // namespace monosl::sim
