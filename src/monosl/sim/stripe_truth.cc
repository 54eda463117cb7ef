#include "monosl/sim/stripe_truth.h"

#include <algorithm>
#include <cmath>
#include <optional>

#include "monosl/core/units.h"
#include "monosl/sim/renderer.h"
#include "monosl/sim/tracer.h"

namespace monosl::sim {
namespace {

// Adjacent surfaces closer than this where the stripe crosses from one to the
// other are one piece (a face running into a wall); farther, two pieces.
constexpr double kJoinMm = 1.0;

class FanTracer {
 public:
  FanTracer(const Sensor& sensor, const Scene& scene, int plane)
      : sensor_(sensor), tracer_(scene), camera_from_world_(CameraFromWorld(sensor, scene)), plane_(plane) {
    const Eigen::Isometry3d world_from_camera = camera_from_world_.inverse();
    const Eigen::Isometry3d world_from_laser = world_from_camera * sensor.camera_from_laser();
    emitter_ = world_from_laser.translation();
    x_axis_ = world_from_laser.linear().col(0);
    const double angle = sensor.plane_angles_rad()[plane];
    toward_scene_ = world_from_laser.linear() * Eigen::Vector3d(0.0, std::sin(angle), std::cos(angle));
    camera_centre_ = world_from_camera.translation();
    laser_from_world_ = world_from_laser.inverse();
  }

  // The lit point at fan angle φ if the camera sees it inside the image.
  std::optional<TruthPoint> At(double phi) const {
    const Eigen::Vector3d direction = std::cos(phi) * toward_scene_ + std::sin(phi) * x_axis_;
    Hit hit;
    if (!tracer_.Trace(emitter_, direction, 1e-6, 1e12, &hit)) return std::nullopt;
    const Eigen::Vector3d to_point = hit.point - camera_centre_;
    const double distance = to_point.norm();
    Hit blocker;
    if (tracer_.Trace(camera_centre_, to_point / distance, 1e-6, distance * (1.0 - 1e-9) - 1e-6, &blocker)) {
      return std::nullopt;
    }
    // Surfaces seen edge-on (the camera in their plane) show no stripe.
    if (std::abs(hit.normal.dot(to_point / distance)) < 1e-6) return std::nullopt;
    TruthPoint p;
    p.world = hit.point;
    p.laser = laser_from_world_ * hit.point;
    p.pixel = sensor_.camera().Project(camera_from_world_ * hit.point);
    p.primitive = hit.primitive;
    if (!p.pixel.allFinite() || !sensor_.camera().Contains(p.pixel)) return std::nullopt;
    return p;
  }

 private:
  const Sensor& sensor_;
  Tracer tracer_;
  Eigen::Isometry3d camera_from_world_, laser_from_world_;
  int plane_;
  Eigen::Vector3d emitter_, x_axis_, toward_scene_, camera_centre_;
};

// True if b continues the stripe a is on: no jump in the image, and either
// the same smooth surface or an adjacent one meeting it (a face running into
// a rounded edge or a wall).
bool Continues(const TruthPoint& a, const TruthPoint& b, double step_mm) {
  if ((b.pixel - a.pixel).norm() >= 4.0) return false;
  return a.primitive == b.primitive || (b.world - a.world).norm() < std::max(8.0 * step_mm, kJoinMm);
}

// The exact end of a piece between a fan angle inside it (φ_in, where
// `inside` lies) and one outside it (φ_out), by bisection.
TruthPoint RefineEnd(const FanTracer& fan, double phi_in, double phi_out, const TruthPoint& inside, double step_mm) {
  TruthPoint last = inside;
  for (int k = 0; k < 48; ++k) {
    const double mid = 0.5 * (phi_in + phi_out);
    const auto p = fan.At(mid);
    // A smooth change of primitive (a face running into a rounded edge) is not an end.
    if (p && Continues(last, *p, step_mm)) {
      phi_in = mid;
      last = *p;
    } else {
      phi_out = mid;
    }
  }
  return last;
}

}  // namespace

std::vector<TruthPiece> TraceStripes(const Sensor& sensor, const Scene& scene, double step_px) {
  std::vector<TruthPiece> pieces;
  const double half_fan = 0.5 * sensor.fan_angle_deg().value_or(30.0) * kRadPerDeg;
  const double step = step_px / sensor.camera().fx();  // rad per sample: about step_px pixels at any range
  const double step_mm = step * sensor.nominal_distance_mm() * 4.0;
  for (int plane = 0; plane < sensor.plane_count(); ++plane) {
    const FanTracer fan(sensor, scene, plane);
    TruthPiece current;
    current.plane = plane;
    auto finish = [&]() {
      if (current.points.size() >= 3) pieces.push_back(current);
      current.points.clear();
    };
    std::optional<TruthPoint> previous;
    double previous_phi = 0.0;
    bool first = true;
    for (double phi = -half_fan; phi <= half_fan; phi += step) {
      const auto p = fan.At(phi);
      if (p && previous && Continues(*previous, *p, step_mm)) {
        current.points.push_back(*p);
      } else {
        if (previous) {
          current.points.push_back(RefineEnd(fan, previous_phi, phi, *previous, step_mm));
          finish();
        }
        if (p) {
          if (!first) current.points.push_back(RefineEnd(fan, phi, previous_phi, *p, step_mm));
          current.points.push_back(*p);
        }
      }
      previous = p;
      previous_phi = phi;
      first = false;
    }
    finish();
  }
  return pieces;
}

}  // namespace monosl::sim
