#include "monosl/gapflush/panel_surfaces.h"

#include <algorithm>
#include <cmath>

#include "monosl/core/fitting.h"
#include "monosl/gapflush/rounded_edge.h"
#include "monosl/triangulate/triangulate.h"

namespace monosl::gapflush {

Eigen::Vector3d RayOnPlane(const Sensor& sensor, const Eigen::Vector2d& pixel, const Plane& plane_laser) {
  const TriangulatedPoint point = Triangulator(sensor).TriangulateOnPlane(pixel, plane_laser);
  return point.ok ? point.laser : Eigen::Vector3d::Constant(NAN);
}

namespace {

constexpr int kRefinements = 3;           // rounds of surface window → edge points
// The surface fit: an inlier band of four robust σ of the window points' scatter, at least 0.02 mm.
const RobustPlaneOptions kSurfaceFit{.band_mm = 0.0, .noise_factor = 4.0, .band_floor_mm = 0.02, .iterations = 100, .seed = 7};

// A plane with its normal towards the sensor (the laser origin).
Plane FacingSensor(Plane p) { return p.offset < 0 ? p.Flipped() : p; }

struct PanelFit {
  bool ok = false;
  Plane plane;
  double rms = 0;
};

// The profile points between `exclusion` and `exclusion + window` behind an edge point.
std::vector<Eigen::Vector3d> WindowPoints(const PanelProfile& profile, const Eigen::Vector3d& edge, const Eigen::Vector3d& gapward,
                                          double exclusion, double window) {
  std::vector<Eigen::Vector3d> points;
  for (const ProfilePoint& p : profile.points) {
    const double behind = (edge - p.laser).dot(gapward);
    if (behind >= exclusion && behind <= exclusion + window) points.push_back(p.laser);
  }
  return points;
}

// Robust plane through the panel's surface windows on all stripes.
PanelFit FitPanel(const std::vector<const PanelProfile*>& profiles, const std::vector<Eigen::Vector3d>& edges,
                  const Eigen::Vector3d& gapward, double exclusion, double window) {
  std::vector<Eigen::Vector3d> points;
  for (size_t k = 0; k < profiles.size(); ++k) {
    const auto w = WindowPoints(*profiles[k], edges[k], gapward, exclusion, window);
    points.insert(points.end(), w.begin(), w.end());
  }
  PanelFit out;
  if (points.size() < 6) return out;
  // The inlier band follows the points' own scatter; the fit fails if every point lies on one stripe.
  const RobustPlaneFit fit = FitPlaneWithRefit(points, kSurfaceFit);
  if (fit.status != RobustPlaneStatus::kOk) return out;
  out.ok = true;
  out.plane = fit.fit.plane;
  out.rms = fit.fit.rms_mm;
  return out;
}

// Single-stripe surface: the plane through the profile line, square to the laser plane.
PanelFit FitPanelOnOneStripe(const PanelProfile& profile, const Eigen::Vector3d& edge, const Eigen::Vector3d& gapward,
                             double exclusion, double window, const Plane& laser_plane) {
  const std::vector<Eigen::Vector3d> points = WindowPoints(profile, edge, gapward, exclusion, window);
  PanelFit out;
  const LineFit line = FitLine(points);
  if (points.size() < 4 || !line.ok) return out;
  const Eigen::Vector3d normal = line.direction.cross(laser_plane.normal);
  if (normal.norm() < 1e-9) return out;
  out.plane = FacingSensor(Plane::ThroughPoint(normal, line.point));
  out.rms = line.rms_mm;
  out.ok = true;
  return out;
}

// The joint's direction in the reference surface: through the edge points of
// both panels, or with one stripe square to it.
Eigen::Vector3d JointDirection(const std::vector<Eigen::Vector3d>& reference_edge, const std::vector<Eigen::Vector3d>& measured_edge,
                               const Plane& reference, const Plane& laser_plane) {
  const Eigen::Vector3d n = reference.normal;
  Eigen::Vector3d d;
  if (reference_edge.size() >= 2) {
    const LineFit a = FitLine(reference_edge), b = FitLine(measured_edge);
    d = a.direction;
    if (b.ok) d += (b.direction.dot(d) < 0 ? -1.0 : 1.0) * b.direction;
  } else {
    d = laser_plane.normal;
  }
  return (d - d.dot(n) * n).normalized();
}

// First edge guesses: the stripes' image ends on their laser planes. False
// (with the reason set) when one cannot be triangulated.
bool GuessEdges(const Sensor& sensor, const std::vector<JointCrossing>& crossings, const std::vector<Plane>& laser_planes, JointGeometry* g) {
  const size_t n = crossings.size();
  g->reference_edge.resize(n);
  g->measured_edge.resize(n);
  g->edge_ok.assign(n, true);
  for (size_t k = 0; k < n; ++k) {
    g->reference_edge[k] = RayOnPlane(sensor, crossings[k].reference.joint_end_px, laser_planes[k]);
    g->measured_edge[k] = RayOnPlane(sensor, crossings[k].measured.joint_end_px, laser_planes[k]);
    if (!g->reference_edge[k].allFinite() || !g->measured_edge[k].allFinite()) {
      g->reason = "a stripe end at the joint cannot be triangulated";
      return false;
    }
  }
  return true;
}

// Both panels' surfaces about this round's edge points, over several stripes or one.
bool FitPanels(const std::vector<JointCrossing>& crossings, const JointGeometry& g, const Eigen::Vector3d& across, double exclusion,
               double window, const Plane& laser_plane, PanelFit* reference, PanelFit* measured, std::string* reason) {
  if (crossings.size() >= 2) {
    std::vector<const PanelProfile*> reference_profiles, measured_profiles;
    for (const JointCrossing& c : crossings) {
      reference_profiles.push_back(&c.reference);
      measured_profiles.push_back(&c.measured);
    }
    *reference = FitPanel(reference_profiles, g.reference_edge, across, exclusion, window);
    *measured = FitPanel(measured_profiles, g.measured_edge, -across, exclusion, window);
  } else {
    *reference = FitPanelOnOneStripe(crossings[0].reference, g.reference_edge[0], across, exclusion, window, laser_plane);
    *measured = FitPanelOnOneStripe(crossings[0].measured, g.measured_edge[0], -across, exclusion, window, laser_plane);
  }
  if (reference->ok && measured->ok) return true;
  *reason = std::string("too few points on the ") + (!reference->ok ? "reference" : "measured") +
            " panel's surface window to fit its surface";
  return false;
}

// The rounded edges' outermost points on this round's surfaces (thesis 5.2.2).
bool PlaceRoundedEdges(const std::vector<JointCrossing>& crossings, const PanelFit& reference, const PanelFit& measured, double r,
                       const std::vector<Plane>& laser_planes, JointGeometry* g) {
  std::vector<const std::vector<ProfilePoint>*> reference_points, measured_points;
  for (const JointCrossing& c : crossings) {
    reference_points.push_back(&c.reference.points);
    measured_points.push_back(&c.measured.points);
  }
  const Eigen::Vector3d& across = g->across_joint;
  const RoundedEdgeFit a = FitRoundedEdges(reference_points, reference.plane, across, g->joint_direction, r, g->reference_edge,
                                           laser_planes, reference.rms);
  const RoundedEdgeFit b = FitRoundedEdges(measured_points, measured.plane, -across, g->joint_direction, r, g->measured_edge,
                                           laser_planes, measured.rms);
  if (!a.ok || !b.ok) {
    char text[160];
    std::snprintf(text, sizeof text, "no rounded edge of radius %.2f mm fits the %s panel's profiles; check the edge radius", r,
                  !a.ok ? "reference" : "measured");
    g->reason = text;
    return false;
  }
  for (size_t k = 0; k < crossings.size(); ++k) {
    g->edge_ok[k] = a.used[k] && b.used[k] && a.outermost[k].allFinite() && b.outermost[k].allFinite();
    if (a.outermost[k].allFinite()) g->reference_edge[k] = a.outermost[k];
    if (b.outermost[k].allFinite()) g->measured_edge[k] = b.outermost[k];
  }
  return true;
}

}  // namespace

JointGeometry FitJointGeometry(const Sensor& sensor, const std::vector<JointCrossing>& crossings, const GapFlushOptions& options) {
  JointGeometry g;
  const size_t n = crossings.size();
  const bool radius = options.edge == EdgeModel::kRadius;
  const double r = radius ? options.edge_radius_mm : 0.0;
  const double exclusion = options.edge_exclusion_mm + r;
  g.joint_direction_assumed = n == 1;

  std::vector<Plane> laser_planes;
  for (const JointCrossing& c : crossings) laser_planes.push_back(sensor.PlaneInLaser(c.plane));
  if (!GuessEdges(sensor, crossings, laser_planes, &g)) return g;
  Eigen::Vector3d across = Eigen::Vector3d::Zero();
  for (size_t k = 0; k < n; ++k) across += g.measured_edge[k] - g.reference_edge[k];
  across.normalize();

  // Surfaces, joint direction and edge points in turn, each round on the last one's edges.
  for (int round = 0; round < kRefinements; ++round) {
    PanelFit reference, measured;
    if (!FitPanels(crossings, g, across, exclusion, options.surface_window_mm, laser_planes[0], &reference, &measured, &g.reason)) {
      return g;
    }
    g.reference_surface = reference.plane;
    g.measured_surface = measured.plane;
    g.joint_direction = JointDirection(g.reference_edge, g.measured_edge, reference.plane, laser_planes[0]);
    across = g.joint_direction.cross(reference.plane.normal).normalized();
    double sense = 0;
    for (size_t k = 0; k < n; ++k) sense += (g.measured_edge[k] - g.reference_edge[k]).dot(across);
    if (sense < 0) across = -across;
    g.across_joint = across;

    if (radius) {
      if (!PlaceRoundedEdges(crossings, reference, measured, r, laser_planes, &g)) return g;
      continue;
    }
    for (size_t k = 0; k < n; ++k) {
      g.reference_edge[k] = RayOnPlane(sensor, crossings[k].reference.joint_end_px, reference.plane);
      g.measured_edge[k] = RayOnPlane(sensor, crossings[k].measured.joint_end_px, measured.plane);
    }
  }
  g.ok = true;
  return g;
}

}  // namespace monosl::gapflush
