#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace monosl::sim {

// Surface pattern in a primitive's own (u, v) coordinates, millimetres.
struct Texture {
  enum class Kind { kNone, kChecker, kRectangle, kNoise, kCircles };
  Kind kind = Kind::kNone;
  Eigen::Vector3d albedo2{0.05, 0.05, 0.05};  // the second colour (checker squares, rectangle mark)
  double square_mm = 10.0;                    // checker square; circle grid pitch
  double radius_mm = 2.5;                     // circle grid: the discs' radius (origin: the first centre, size: the last's offset)
  Eigen::Vector2d origin{0.0, 0.0};           // checker phase, rectangle corner (u, v)
  Eigen::Vector2d size{10.0, 10.0};           // rectangle mark size; checker extent (0 = unbounded)
  double amplitude = 0.05;                    // noise: relative albedo variation
  double scale_mm = 2.0;                      // noise: feature size
  uint64_t seed = 1;
  double grain = 0.0;  // relative albedo variation laid over any pattern (noise of feature size scale_mm); 0 = none
};

struct Material {
  Eigen::Vector3d albedo{0.8, 0.8, 0.8};  // diffuse reflectance per RGB channel, 0…1
  Texture texture;
  double specular = 0.0;     // strength of the laser glint lobe (0 = matte)
  double shininess = 200.0;  // Phong exponent of the glint
  // A clear coat over the diffuse base (see clear_coat.h): its reflectance
  // at normal incidence (0 = none; car paint 0.04–0.08) and the Blinn-Phong
  // exponent of its highlight (150–800 for a polished coat).
  double coat = 0.0;
  double coat_exponent = 400.0;
};

// A surface hit: distance along the ray, position, outward normal, (u, v).
struct Hit {
  double t = 0.0;
  Eigen::Vector3d point{0, 0, 0};
  Eigen::Vector3d normal{0, 0, 1};
  Eigen::Vector2d uv{0, 0};
  int primitive = -1;
};

// One shape of a scene, placed by `world_from_local`.
//   rectangle   local z = 0, |x| ≤ size.x/2, |y| ≤ size.y/2, normal +z
//   box         centred, |x| ≤ size.x/2 …
//   cylinder    axis along local x, |x| ≤ length/2, radius r, the part with
//               angle φ = atan2(y, z) in [angle_from, angle_to] (φ = 0 is +z)
//   sphere      centred, radius r
//   heightfield z = heights(row j, column i) at x = i·cell, y = j·cell, bilinear
struct Primitive {
  enum class Kind { kRectangle, kBox, kCylinder, kSphere, kHeightField };
  Kind kind = Kind::kRectangle;
  std::string name;
  Eigen::Isometry3d world_from_local = Eigen::Isometry3d::Identity();
  Material material;
  Eigen::Vector3d size{10, 10, 10};  // rectangle (x, y), box (x, y, z)
  double radius = 5.0;               // cylinder, sphere
  double length = 10.0;              // cylinder
  double angle_from = -M_PI, angle_to = M_PI;  // cylinder
  cv::Mat heights;                   // heightfield, CV_64F
  double cell = 1.0;                 // heightfield grid step (mm)

  static Primitive Rectangle(std::string name, const Eigen::Isometry3d& pose, double width, double height, Material m);
  static Primitive Box(std::string name, const Eigen::Isometry3d& pose, const Eigen::Vector3d& size, Material m);
  static Primitive Cylinder(std::string name, const Eigen::Isometry3d& pose, double radius, double length,
                            double angle_from, double angle_to, Material m);
  static Primitive Sphere(std::string name, const Eigen::Vector3d& centre, double radius, Material m);
  static Primitive HeightField(std::string name, const Eigen::Isometry3d& pose, cv::Mat heights, double cell, Material m);
};

// A bright spot that is not part of the geometry: stray light, a lamp glint.
struct StraySpot {
  Eigen::Vector2d pixel{0, 0};
  double radius_px = 10.0;
  double intensity = 1.0;     // relative to full scale at gain 1
  bool in_laser_off = false;  // also present in the laser-off image
};

// A long lamp (a fluorescent tube, an LED bar) over the scene: it lights
// nothing measurably, but a clear coat mirrors it as a bright band, the same
// in the laser-on and the laser-off image. In the world frame; `radiance`
// relative to full scale at gain 1, so a coat of reflectance F shows F times
// it (a tube of 20 saturates in paint of 0.05).
struct RoomLight {
  Eigen::Vector3d from{0, 0, 0}, to{0, 0, 0};
  double radius_mm = 5.0;
  double radiance = 20.0;
};

// Faint light in the shape of a laser sheet that is not one of the sensor's
// planes: a reflection of the fan off a glossy surface, lighting the scene
// from the laser's emitter. In the world frame; `power` as LaserOptions::power.
struct GhostSheet {
  Eigen::Vector3d normal{0, 1, 0};
  double offset = 0.0;
  double power = 0.05;
};

struct Scene {
  // The frame primitives are given in: the sensor's laser frame (as monosl
  // reports 3D results) or the camera frame.
  enum class Frame { kLaser, kCamera };
  Frame frame = Frame::kLaser;
  std::vector<Primitive> primitives;
  double ambient = 0.15;                       // diffuse light level on a white surface, 0…1
  Eigen::Vector3d ambient_colour{1, 1, 1};
  std::vector<StraySpot> stray_spots;
  std::vector<GhostSheet> ghost_sheets;
  std::vector<RoomLight> room_lights;

  const Primitive* Find(const std::string& name) const;
};

// Closest intersection of a ray (origin, unit direction, in the world frame)
// with one primitive at distance t in (t_min, t_max).
bool Intersect(const Primitive& primitive, const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
               double t_min, double t_max, Hit* hit);

// Diffuse albedo of a material at (u, v).
Eigen::Vector3d AlbedoAt(const Material& material, const Eigen::Vector2d& uv);

// Axis-aligned world-space bounds of a primitive.
void WorldBounds(const Primitive& primitive, Eigen::Vector3d* lo, Eigen::Vector3d* hi);

}  // namespace monosl::sim
