#include "monosl/sim/tracer.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace monosl::sim {
namespace {

void LocalBounds(const Primitive& p, Eigen::Vector3d* lo, Eigen::Vector3d* hi) {
  switch (p.kind) {
    case Primitive::Kind::kRectangle:
      *hi = Eigen::Vector3d(0.5 * p.size.x(), 0.5 * p.size.y(), 0.0);
      *lo = -*hi;
      return;
    case Primitive::Kind::kBox:
      *hi = 0.5 * p.size;
      *lo = -*hi;
      return;
    case Primitive::Kind::kCylinder:
      *hi = Eigen::Vector3d(0.5 * p.length, p.radius, p.radius);
      *lo = -*hi;
      return;
    case Primitive::Kind::kSphere:
      *hi = Eigen::Vector3d::Constant(p.radius);
      *lo = -*hi;
      return;
    case Primitive::Kind::kHeightField: {
      double min_h, max_h;
      cv::minMaxLoc(p.heights, &min_h, &max_h);
      *lo = Eigen::Vector3d(0.0, 0.0, min_h);
      *hi = Eigen::Vector3d((p.heights.cols - 1) * p.cell, (p.heights.rows - 1) * p.cell, max_h);
      return;
    }
  }
}

// Slab test of a ray against an axis-aligned box: entry and exit distances.
bool RayBox(const Eigen::Vector3d& o, const Eigen::Vector3d& d, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi,
            double* t_enter, double* t_exit, int* enter_axis) {
  double t0 = -std::numeric_limits<double>::infinity(), t1 = std::numeric_limits<double>::infinity();
  int axis = -1;
  for (int a = 0; a < 3; ++a) {
    if (std::abs(d[a]) < 1e-300) {
      if (o[a] < lo[a] || o[a] > hi[a]) return false;
      continue;
    }
    const double inv = 1.0 / d[a];
    double ta = (lo[a] - o[a]) * inv, tb = (hi[a] - o[a]) * inv;
    if (ta > tb) std::swap(ta, tb);
    if (ta > t0) {
      t0 = ta;
      axis = a;
    }
    t1 = std::min(t1, tb);
    if (t0 > t1) return false;
  }
  *t_enter = t0;
  *t_exit = t1;
  if (enter_axis) *enter_axis = axis;
  return true;
}

double HeightAt(const cv::Mat& h, double cell, double x, double y, double* dhdx = nullptr, double* dhdy = nullptr) {
  const double gx = std::clamp(x / cell, 0.0, h.cols - 1.000001), gy = std::clamp(y / cell, 0.0, h.rows - 1.000001);
  const int i = static_cast<int>(gx), j = static_cast<int>(gy);
  const double fx = gx - i, fy = gy - j;
  const double* r0 = h.ptr<double>(j);
  const double* r1 = h.ptr<double>(j + 1);
  const double a = r0[i], b = r0[i + 1], c = r1[i], d = r1[i + 1];
  if (dhdx) *dhdx = ((1 - fy) * (b - a) + fy * (d - c)) / cell;
  if (dhdy) *dhdy = ((1 - fx) * (c - a) + fx * (d - b)) / cell;
  return (1 - fy) * ((1 - fx) * a + fx * b) + fy * ((1 - fx) * c + fx * d);
}

bool AngleInRange(double phi, double from, double to) {
  const double span = to - from;
  if (span >= 2.0 * M_PI - 1e-12) return true;
  double rel = std::fmod(phi - from, 2.0 * M_PI);
  if (rel < 0) rel += 2.0 * M_PI;
  return rel <= span;
}

// A hit in a primitive's local frame: distance along the ray, normal, texture coordinates.
struct LocalHit {
  double t = 0;
  Eigen::Vector3d normal;
  Eigen::Vector2d uv;
};

bool HitRectangle(const Primitive& p, const Eigen::Vector3d& o, const Eigen::Vector3d& d, double t_min, double t_max, LocalHit* hit) {
  if (std::abs(d.z()) < 1e-15) return false;
  const double t = -o.z() / d.z();
  if (t <= t_min || t >= t_max) return false;
  const double x = o.x() + t * d.x(), y = o.y() + t * d.y();
  const double hw = 0.5 * p.size.x(), hh = 0.5 * p.size.y();
  if (std::abs(x) > hw || std::abs(y) > hh) return false;
  *hit = {t, Eigen::Vector3d::UnitZ(), Eigen::Vector2d(x + hw, y + hh)};
  return true;
}

bool HitBox(const Primitive& p, const Eigen::Vector3d& o, const Eigen::Vector3d& d, double t_min, double t_max, LocalHit* hit) {
  const Eigen::Vector3d hi = 0.5 * p.size;
  double t0, t1;
  int axis;
  if (!RayBox(o, d, -hi, hi, &t0, &t1, &axis)) return false;
  double t = t0;
  if (t <= t_min) t = t1;  // starting inside
  if (t <= t_min || t >= t_max || axis < 0) return false;
  const Eigen::Vector3d q = o + t * d;
  // The face hit: the coordinate closest to its bound.
  int face = 0;
  double best = 1e300;
  for (int a = 0; a < 3; ++a) {
    const double gap = std::abs(std::abs(q[a]) - hi[a]);
    if (gap < best) {
      best = gap;
      face = a;
    }
  }
  hit->normal = Eigen::Vector3d::Zero();
  hit->normal[face] = q[face] >= 0 ? 1.0 : -1.0;
  const int b = (face + 1) % 3, c = (face + 2) % 3;
  hit->uv = Eigen::Vector2d(q[b] + hi[b], q[c] + hi[c]);
  hit->t = t;
  return true;
}

bool HitCylinder(const Primitive& p, const Eigen::Vector3d& o, const Eigen::Vector3d& d, double t_min, double t_max, LocalHit* hit) {
  const double a = d.y() * d.y() + d.z() * d.z();
  if (a < 1e-18) return false;
  const double b = o.y() * d.y() + o.z() * d.z();
  const double c = o.y() * o.y() + o.z() * o.z() - p.radius * p.radius;
  const double disc = b * b - a * c;
  if (disc < 0) return false;
  const double root = std::sqrt(disc);
  for (double t : {(-b - root) / a, (-b + root) / a}) {
    if (t <= t_min || t >= t_max) continue;
    const Eigen::Vector3d q = o + t * d;
    if (std::abs(q.x()) > 0.5 * p.length) continue;
    const double phi = std::atan2(q.y(), q.z());
    if (!AngleInRange(phi, p.angle_from, p.angle_to)) continue;
    double rel = std::fmod(phi - p.angle_from, 2.0 * M_PI);
    if (rel < 0) rel += 2.0 * M_PI;
    *hit = {t, Eigen::Vector3d(0.0, q.y(), q.z()) / p.radius, Eigen::Vector2d(q.x() + 0.5 * p.length, p.radius * rel)};
    return true;
  }
  return false;
}

bool HitSphere(const Primitive& p, const Eigen::Vector3d& o, const Eigen::Vector3d& d, double t_min, double t_max, LocalHit* hit) {
  const double b = o.dot(d);
  const double c = o.squaredNorm() - p.radius * p.radius;
  const double disc = b * b - c;
  if (disc < 0) return false;
  const double root = std::sqrt(disc);
  for (double t : {-b - root, -b + root}) {
    if (t <= t_min || t >= t_max) continue;
    const Eigen::Vector3d q = o + t * d;
    *hit = {t, q / p.radius,
            Eigen::Vector2d(p.radius * std::atan2(q.y(), q.x()), p.radius * std::acos(std::clamp(q.z() / p.radius, -1.0, 1.0)))};
    return true;
  }
  return false;
}

// Marches the ray through the height field's bounds in steps of half a cell,
// then bisects the step where it passes below the surface.
bool HitHeightField(const Primitive& p, const Eigen::Vector3d& o, const Eigen::Vector3d& d, double t_min, double t_max, LocalHit* hit) {
  Eigen::Vector3d lo, hi;
  LocalBounds(p, &lo, &hi);
  lo.z() -= 1e-9;
  hi.z() += 1e-9;
  double t0, t1;
  int axis;
  if (!RayBox(o, d, lo, hi, &t0, &t1, &axis)) return false;
  t0 = std::max(t0, t_min);
  t1 = std::min(t1, t_max);
  if (t0 >= t1) return false;
  auto f = [&](double t) {
    const Eigen::Vector3d q = o + t * d;
    return q.z() - HeightAt(p.heights, p.cell, q.x(), q.y());
  };
  if (f(t0) < 0) return false;  // entering below the surface (through a skirt): not modelled as a surface
  const double horizontal = std::hypot(d.x(), d.y());
  const double step = horizontal > 1e-12 ? std::min(0.5 * p.cell / horizontal, t1 - t0) : (t1 - t0);
  double ta = t0;
  for (double tb = std::min(t0 + step, t1);; tb = std::min(tb + step, t1)) {
    if (f(tb) <= 0) {
      for (int k = 0; k < 50; ++k) {
        const double tm = 0.5 * (ta + tb);
        if (f(tm) > 0) ta = tm; else tb = tm;
      }
      const Eigen::Vector3d q = o + tb * d;
      double hx, hy;
      HeightAt(p.heights, p.cell, q.x(), q.y(), &hx, &hy);
      *hit = {tb, Eigen::Vector3d(-hx, -hy, 1.0).normalized(), q.head<2>()};
      return true;
    }
    ta = tb;
    if (tb >= t1) return false;
  }
}

// Intersections in the primitive's local frame; `normal` and `uv` local.
bool IntersectLocal(const Primitive& p, const Eigen::Vector3d& o, const Eigen::Vector3d& d, double t_min, double t_max,
                    double* t_out, Eigen::Vector3d* normal, Eigen::Vector2d* uv) {
  LocalHit hit;
  bool found = false;
  switch (p.kind) {
    case Primitive::Kind::kRectangle:
      found = HitRectangle(p, o, d, t_min, t_max, &hit);
      break;
    case Primitive::Kind::kBox:
      found = HitBox(p, o, d, t_min, t_max, &hit);
      break;
    case Primitive::Kind::kCylinder:
      found = HitCylinder(p, o, d, t_min, t_max, &hit);
      break;
    case Primitive::Kind::kSphere:
      found = HitSphere(p, o, d, t_min, t_max, &hit);
      break;
    case Primitive::Kind::kHeightField:
      found = HitHeightField(p, o, d, t_min, t_max, &hit);
      break;
  }
  if (!found) return false;
  *t_out = hit.t;
  *normal = hit.normal;
  *uv = hit.uv;
  return true;
}

}  // namespace

Tracer::Tracer(const Scene& scene) : scene_(scene) {
  placed_.reserve(scene.primitives.size());
  for (const Primitive& p : scene.primitives) {
    Placed placed;
    placed.primitive = &p;
    const Eigen::Isometry3d local_from_world = p.world_from_local.inverse();
    placed.local_from_world_r = local_from_world.linear();
    placed.local_from_world_t = local_from_world.translation();
    WorldBounds(p, &placed.lo, &placed.hi);
    placed_.push_back(placed);
  }
}

void WorldBounds(const Primitive& p, Eigen::Vector3d* lo, Eigen::Vector3d* hi) {
  Eigen::Vector3d llo, lhi;
  LocalBounds(p, &llo, &lhi);
  *lo = Eigen::Vector3d::Constant(1e300);
  *hi = Eigen::Vector3d::Constant(-1e300);
  for (int corner = 0; corner < 8; ++corner) {
    const Eigen::Vector3d local((corner & 1) ? lhi.x() : llo.x(), (corner & 2) ? lhi.y() : llo.y(),
                                (corner & 4) ? lhi.z() : llo.z());
    const Eigen::Vector3d world = p.world_from_local * local;
    *lo = lo->cwiseMin(world);
    *hi = hi->cwiseMax(world);
  }
  // A margin against rounding on flat primitives.
  *lo -= Eigen::Vector3d::Constant(1e-9);
  *hi += Eigen::Vector3d::Constant(1e-9);
}

bool Tracer::IntersectPlaced(const Placed& p, const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                             double t_min, double t_max, Hit* hit) const {
  const Eigen::Vector3d o = p.local_from_world_r * origin + p.local_from_world_t;
  const Eigen::Vector3d d = p.local_from_world_r * direction;
  double t;
  Eigen::Vector3d normal;
  Eigen::Vector2d uv;
  if (!IntersectLocal(*p.primitive, o, d, t_min, t_max, &t, &normal, &uv)) return false;
  hit->t = t;
  hit->point = origin + t * direction;
  hit->normal = p.local_from_world_r.transpose() * normal;
  hit->uv = uv;
  return true;
}

bool Tracer::Trace(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction, double t_min, double t_max,
                   Hit* hit, const std::vector<int>* candidates) const {
  bool found = false;
  const int n = candidates ? static_cast<int>(candidates->size()) : static_cast<int>(placed_.size());
  for (int k = 0; k < n; ++k) {
    const int i = candidates ? (*candidates)[k] : k;
    Hit h;
    if (IntersectPlaced(placed_[i], origin, direction, t_min, t_max, &h)) {
      t_max = h.t;
      h.primitive = i;
      *hit = h;
      found = true;
    }
  }
  return found;
}

bool Tracer::Occluded(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction, double t_min, double t_max) const {
  for (const Placed& p : placed_) {
    double t0, t1;
    if (!RayBox(origin, direction, p.lo, p.hi, &t0, &t1, nullptr) || t1 <= t_min || t0 >= t_max) continue;
    Hit h;
    if (IntersectPlaced(p, origin, direction, t_min, t_max, &h)) return true;
  }
  return false;
}

std::vector<int> Tracer::CandidatesInView(const Eigen::Isometry3d& camera_from_world, const Eigen::Vector2d& lo,
                                          const Eigen::Vector2d& hi) const {
  std::vector<int> out;
  for (size_t i = 0; i < placed_.size(); ++i) {
    const Placed& p = placed_[i];
    Eigen::Vector2d plo = Eigen::Vector2d::Constant(1e300), phi = Eigen::Vector2d::Constant(-1e300);
    bool behind = false;
    for (int corner = 0; corner < 8 && !behind; ++corner) {
      const Eigen::Vector3d world((corner & 1) ? p.hi.x() : p.lo.x(), (corner & 2) ? p.hi.y() : p.lo.y(),
                                  (corner & 4) ? p.hi.z() : p.lo.z());
      const Eigen::Vector3d c = camera_from_world * world;
      if (c.z() <= 1e-6) {
        behind = true;
        break;
      }
      const Eigen::Vector2d n = c.head<2>() / c.z();
      plo = plo.cwiseMin(n);
      phi = phi.cwiseMax(n);
    }
    if (behind || (plo.x() <= hi.x() && phi.x() >= lo.x() && plo.y() <= hi.y() && phi.y() >= lo.y())) {
      out.push_back(static_cast<int>(i));
    }
  }
  return out;
}

bool Intersect(const Primitive& primitive, const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
               double t_min, double t_max, Hit* hit) {
  Scene scene;
  scene.primitives.push_back(primitive);
  const Tracer tracer(scene);
  return tracer.Trace(origin, direction, t_min, t_max, hit);
}

}  // namespace monosl::sim
