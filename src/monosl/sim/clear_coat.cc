#include "monosl/sim/clear_coat.h"

#include <algorithm>
#include <cmath>

namespace monosl::sim {
namespace {

Eigen::Vector3d MirroredPoint(const Plane& mirror, const Eigen::Vector3d& p) { return p - 2.0 * mirror.SignedDistance(p) * mirror.normal; }
Eigen::Vector3d MirroredDirection(const Plane& mirror, const Eigen::Vector3d& d) { return d - 2.0 * mirror.normal.dot(d) * mirror.normal; }

// Closest approach of the ray o + t·d (t > 0, d unit) to the segment a–b:
// the distance, and the ray's t there.
double RaySegmentDistance(const Eigen::Vector3d& o, const Eigen::Vector3d& d, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                          double* t_ray) {
  const Eigen::Vector3d u = b - a, w = o - a;
  const double uu = u.squaredNorm(), ud = u.dot(d), uw = u.dot(w), dw = d.dot(w);
  const double denominator = uu - ud * ud;  // uu·|d|² − (u·d)², |d| = 1
  double s = denominator > 1e-12 * uu ? (uw - ud * dw) / denominator : 0.0;
  s = std::clamp(s, 0.0, 1.0);
  const Eigen::Vector3d on_segment = a + s * u;
  const double t = std::max(0.0, d.dot(on_segment - o));
  *t_ray = t;
  return (o + t * d - on_segment).norm();
}

}  // namespace

double SchlickReflectance(double f0, double cos_theta) {
  const double c = 1.0 - std::clamp(cos_theta, 0.0, 1.0);
  return f0 + (1.0 - f0) * c * c * c * c * c;
}

double CoatHighlight(const Material& material, const Eigen::Vector3d& normal, const Eigen::Vector3d& to_light,
                     const Eigen::Vector3d& to_viewer) {
  if (material.coat <= 0.0) return 0.0;
  const double cos_light = normal.dot(to_light);
  if (cos_light <= 0.0 || normal.dot(to_viewer) <= 0.0) return 0.0;
  const Eigen::Vector3d half = (to_light + to_viewer).normalized();
  const double e = material.coat_exponent;
  return SchlickReflectance(material.coat, half.dot(to_viewer)) * (e + 8.0) / 8.0 * std::pow(std::max(0.0, normal.dot(half)), e) *
         cos_light;
}

double CoatTransmission(const Material& material, double cos_in, double cos_out) {
  if (material.coat <= 0.0) return 1.0;
  return (1.0 - SchlickReflectance(material.coat, cos_in)) * (1.0 - SchlickReflectance(material.coat, cos_out));
}

double MirroredRoomLights(const Scene& scene, const Tracer& tracer, const Material& material, const Eigen::Vector3d& point,
                          const Eigen::Vector3d& normal, const Eigen::Vector3d& view_direction) {
  if (material.coat <= 0.0 || scene.room_lights.empty()) return 0.0;
  const double cos_view = -normal.dot(view_direction);
  if (cos_view <= 0.0) return 0.0;
  const Eigen::Vector3d reflected = view_direction + 2.0 * cos_view * normal;
  double radiance = 0.0;
  for (const RoomLight& light : scene.room_lights) {
    double t = 0.0;
    const double q = RaySegmentDistance(point, reflected, light.from, light.to, &t) / light.radius_mm;
    if (q >= 1.0 || t <= 0.0) continue;
    // A tube's glow falls off smoothly to its rim (a diffuser, not a hard edge).
    const double profile = (1.0 - q * q) * (1.0 - q * q);
    if (tracer.Occluded(point, reflected, 1e-6, t)) continue;
    radiance += light.radiance * profile;
  }
  return radiance * SchlickReflectance(material.coat, cos_view);
}

std::vector<LaserMirror> LaserMirrors(const Scene& scene, const Eigen::Vector3d& emitter, const Eigen::Vector3d& x_axis,
                                      const std::vector<Plane>& sheets) {
  std::vector<LaserMirror> mirrors;
  for (size_t i = 0; i < scene.primitives.size(); ++i) {
    const Primitive& p = scene.primitives[i];
    if (p.kind != Primitive::Kind::kRectangle || p.material.coat <= 0.0) continue;
    LaserMirror m;
    m.primitive = static_cast<int>(i);
    m.plane = Plane::ThroughPoint(p.world_from_local.linear().col(2), p.world_from_local.translation());
    if (std::abs(m.plane.SignedDistance(emitter)) < 1e-9) continue;  // seen edge-on by the laser
    m.emitter = MirroredPoint(m.plane, emitter);
    m.x_axis = MirroredDirection(m.plane, x_axis);
    for (const Plane& sheet : sheets) {
      const Eigen::Vector3d n = MirroredDirection(m.plane, sheet.normal);
      m.sheets.push_back(Plane{n, -n.dot(MirroredPoint(m.plane, sheet.PointNearestOrigin()))});
    }
    m.local_from_world = p.world_from_local.inverse();
    m.half_size = 0.5 * p.size.head<2>();
    mirrors.push_back(std::move(m));
  }
  return mirrors;
}

bool MirrorPoint(const LaserMirror& mirror, const Eigen::Vector3d& point, Eigen::Vector3d* on_mirror) {
  const double s_point = mirror.plane.SignedDistance(point), s_emitter = mirror.plane.SignedDistance(mirror.emitter);
  // In front of the mirror: on the real emitter's side, which is the mirrored one's other side.
  if (s_point * s_emitter >= 0.0) return false;
  const double t = s_point / (s_point - s_emitter);
  *on_mirror = point + t * (mirror.emitter - point);
  const Eigen::Vector3d local = mirror.local_from_world * *on_mirror;
  return std::abs(local.x()) <= mirror.half_size.x() && std::abs(local.y()) <= mirror.half_size.y();
}

}  // namespace monosl::sim
