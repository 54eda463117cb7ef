// The face's pose from the rectangle's visible edges and the laser line.
//
// The thesis (eq. 4-9 … 4-18) solves for the hidden vertices P3, P4 through
// the homography of a rectangle whose far edge it does not see, and gets
// the scale by fusing that with the laser's two points (eq. 4-13); the
// derivation leaves w1…w4 underdetermined and mixes the virtual vertices
// with the real ones. The geometry needs none of the hidden edge:
//
//   · every image line l (undistorted pixels) back-projects to the plane
//     through the camera centre with normal Kᵀl;
//   · the laser's crossings with the sides, p5 = l5 × l2 and p6 = l5 × l4,
//     lie on the calibrated laser plane: their rays meet it in the metric
//     points P5, P6 on the face (eq. 4-13 as a ray–plane intersection);
//   · the sides are parallel in space, so their direction is the
//     intersection of their back-projected planes, d = Kᵀl2 × Kᵀl4 (the
//     vanishing point of l2 and l4);
//   · the face holds d and P6 − P5: its normal is n = d × (P6 − P5);
//   · the visible vertices are the rays of p1 = l1 × l2 and p2 = l1 × l4
//     met with the face plane; |P1P2| is the visible edge (eq. 4-19).
//
// That direct solution does not use the right angle at P1 and P2. A least
// squares fit then imposes it: a rectangle corner (pose and edge length,
// 7 parameters) whose projected sides and laser line match the four image
// lines, each line weighted by how many points it was fitted to. The
// object's frame then replaces eq. 4-21, 4-22.
#include "monosl/core/geometry.h"
#include "monosl/core/option_check.h"
#include "monosl/core/units.h"
#include "monosl/slip/face_pose.h"

#include <ceres/ceres.h>
#include <ceres/rotation.h>
#include <cmath>

namespace monosl::slip {
namespace {

constexpr double kMinLineSigmaPx = 0.02;  // floor on a line's point scatter when weighting it

Eigen::Vector3d Ray(const Eigen::Matrix3d& k_inverse, const Eigen::Vector2d& undistorted) {
  return k_inverse * Eigen::Vector3d(undistorted.x(), undistorted.y(), 1.0);
}

// An image line summarised for least squares: the sum of its points'
// squared distances from a candidate line equals (to first order) that of
// two points a length/√12 either side of the centroid, times count/2.
struct LineSummary {
  Eigen::Vector2d a, b;
  double weight;
};

LineSummary Summarise(const ImageLine& line) {
  const double half = line.length_px / (2.0 * std::sqrt(3.0));
  return {line.centroid - half * line.direction, line.centroid + half * line.direction,
          std::sqrt(0.5 * line.count) / std::max(line.rms_px, kMinLineSigmaPx)};
}

// Residuals of the rectangle corner against the four image lines.
struct CornerModel {
  Eigen::Matrix3d k;
  Eigen::Matrix3d r0;  // rotation about which the parameters turn
  Eigen::Vector4d laser;
  std::array<LineSummary, 4> lines;  // l1, l2, l4, l5

  template <typename T>
  static Eigen::Matrix<T, 2, 1> Project(const Eigen::Matrix3d& k, const Eigen::Matrix<T, 3, 1>& x) {
    const Eigen::Matrix<T, 3, 1> p = k.cast<T>() * x;
    return Eigen::Matrix<T, 2, 1>(p.x() / p.z(), p.y() / p.z());
  }
  template <typename T>
  static void Distances(const LineSummary& s, const Eigen::Matrix<T, 2, 1>& p, const Eigen::Matrix<T, 2, 1>& q, T* out) {
    Eigen::Matrix<T, 2, 1> normal(-(q - p).y(), (q - p).x());
    normal /= normal.norm();
    out[0] = T(s.weight) * normal.dot(s.a.cast<T>() - p);
    out[1] = T(s.weight) * normal.dot(s.b.cast<T>() - p);
  }

  template <typename T>
  bool operator()(const T* turn, const T* origin, const T* width, T* residuals) const {
    T r_delta[9];
    ceres::AngleAxisToRotationMatrix(turn, ceres::ColumnMajorAdapter3x3(r_delta));
    const Eigen::Map<const Eigen::Matrix<T, 3, 3>> delta(r_delta);
    const Eigen::Matrix<T, 3, 3> r = r0.cast<T>() * delta;
    const Eigen::Matrix<T, 3, 1> x = r.col(0), y = r.col(1), z = r.col(2);
    const Eigen::Matrix<T, 3, 1> p1(origin[0], origin[1], origin[2]);
    const Eigen::Matrix<T, 3, 1> p2 = p1 + width[0] * x;
    const T step(10.0);  // mm along a side, to get a second point of its image
    Distances(lines[0], Project(k, p1), Project(k, p2), residuals + 0);
    Distances(lines[1], Project(k, p1), Project<T>(k, p1 + step * y), residuals + 2);
    Distances(lines[2], Project(k, p2), Project<T>(k, p2 + step * y), residuals + 4);
    // The laser on the face: where the laser plane meets the face plane.
    const Eigen::Matrix<T, 3, 1> n_laser = laser.head<3>().cast<T>();
    const T d_laser = T(laser[3]), d_face = -z.dot(p1);
    const Eigen::Matrix<T, 3, 1> u = n_laser.cross(z);
    const Eigen::Matrix<T, 3, 1> x0 = (-d_laser * z.cross(u) - d_face * u.cross(n_laser)) / u.squaredNorm();
    // Anchor the laser line's two image points near the face's visible part.
    const Eigen::Matrix<T, 3, 1> mid = x0 + u.dot(p1 - x0) / u.squaredNorm() * u;
    Distances(lines[3], Project(k, mid), Project<T>(k, mid + step * u / u.norm()), residuals + 6);
    return true;
  }
};

double LineDistancePx(const LineSummary& s, const Eigen::Vector2d& p, const Eigen::Vector2d& q) {
  const Eigen::Vector2d normal = Eigen::Vector2d(-(q - p).y(), (q - p).x()).normalized();
  return std::sqrt(0.5 * (std::pow(normal.dot(s.a - p), 2) + std::pow(normal.dot(s.b - p), 2)));
}

// Refines the corner's pose and the visible edge's width by least squares on
// the four image lines (Ceres); false when it does not converge.
bool RefineCorner(const CornerModel& model, double turn[3], double origin[3], double* width, Eigen::Matrix3d* r) {
  ceres::Problem problem;
  problem.AddResidualBlock(new ceres::AutoDiffCostFunction<CornerModel, 8, 3, 3, 1>(new CornerModel(model)), nullptr, turn, origin, width);
  ceres::Solver::Options solver;
  solver.linear_solver_type = ceres::DENSE_QR;
  solver.max_num_iterations = 20;
  solver.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(solver, &problem, &summary);
  if (!std::isfinite(summary.final_cost) || *width <= 0) return false;
  Eigen::Matrix3d delta;
  ceres::AngleAxisToRotationMatrix(turn, ceres::ColumnMajorAdapter3x3(delta.data()));
  *r = *r * delta;
  return true;
}

// How well the corner reproduces the four image lines: RMS of their
// distances (px) from the projected edges and laser crossings.
double ReprojectionRms(const CornerModel& model, const std::array<Eigen::Vector3d, 2>& corners,
                       const std::array<Eigen::Vector3d, 2>& crossings, const Eigen::Vector3d& side) {
  auto project = [&](const Eigen::Vector3d& x) { return CornerModel::Project<double>(model.k, x); };
  double sum = 0;
  sum += std::pow(LineDistancePx(model.lines[0], project(corners[0]), project(corners[1])), 2);
  sum += std::pow(LineDistancePx(model.lines[1], project(corners[0]), project(corners[0] + 10.0 * side)), 2);
  sum += std::pow(LineDistancePx(model.lines[2], project(corners[1]), project(corners[1] + 10.0 * side)), 2);
  sum += std::pow(LineDistancePx(model.lines[3], project(crossings[0]), project(crossings[1])), 2);
  return std::sqrt(sum / 4.0);
}

}  // namespace

void PoseOptions::Check() const {
  OptionCheck("slip pose options").Rule(max_rms_px > 0 && max_rms_px <= 100, "max_rms_px", max_rms_px, "in (0, 100] px");
}

FacePose EstimateFacePose(const SlipFeatures& features, const Sensor& sensor, const PoseOptions& options) {
  options.Check();
  FacePose out;
  if (!features.found()) {
    out.status = features.status;
    out.reason = features.reason;
    return out;
  }
  const PinholeCamera& camera = sensor.camera();
  const Eigen::Matrix3d& k = camera.camera_matrix();
  const Eigen::Matrix3d k_inverse = k.inverse();
  const Plane& laser = sensor.laser_planes().at(0);
  auto fail = [&](const std::string& why) {
    out.status = SlipStatus::kInconsistent;
    out.reason = why;
    return out;
  };

  // Direct solution.
  const Eigen::Vector3d& l1 = features.end_edge.homogeneous;
  const Eigen::Vector3d& l2 = features.sides[0].homogeneous;
  const Eigen::Vector3d& l4 = features.sides[1].homogeneous;
  const Eigen::Vector3d& l5 = features.laser.homogeneous;
  const auto p5 = Intersect(l5, l2), p6 = Intersect(l5, l4), p1 = Intersect(l1, l2), p2 = Intersect(l1, l4);
  if (!p5 || !p6 || !p1 || !p2) return fail("the rectangle's edges or the laser line are parallel in the image");
  const Eigen::Vector3d camera_centre = Eigen::Vector3d::Zero();
  const auto q5 = RayPlaneIntersection(camera_centre, Ray(k_inverse, *p5), laser), q6 = RayPlaneIntersection(camera_centre, Ray(k_inverse, *p6), laser);
  if (!q5 || !q6) return fail("the laser's crossings with the sides do not meet the laser plane in front of the camera");
  Eigen::Vector3d d = (k.transpose() * l2).cross(k.transpose() * l4);
  Eigen::Vector3d n = d.cross(*q6 - *q5);
  if (n.norm() < 1e-12 * d.norm() * (*q6 - *q5).norm()) return fail("the laser runs along the sides");
  n.normalize();
  if (n.dot(*q5) < 0) n = -n;
  const Plane face = Plane::ThroughPoint(n, 0.5 * (*q5 + *q6));
  const auto c1 = RayPlaneIntersection(camera_centre, Ray(k_inverse, *p1), face), c2 = RayPlaneIntersection(camera_centre, Ray(k_inverse, *p2), face);
  if (!c1 || !c2) return fail("the visible vertices do not meet the face plane in front of the camera");
  const Eigen::Vector3d x0 = (*c2 - *c1).normalized();
  d = d.normalized();
  out.skew_deg = std::abs(90.0 - std::acos(std::clamp(std::abs(x0.dot(d)), 0.0, 1.0)) * kDegPerRad);

  Eigen::Matrix3d r;
  r.col(0) = x0;
  r.col(2) = n;
  r.col(1) = n.cross(x0);
  double origin[3] = {c1->x(), c1->y(), c1->z()};
  double width = (*c2 - *c1).norm();
  double turn[3] = {0, 0, 0};

  const CornerModel model{k, r, laser.Coefficients(),
                          {Summarise(features.end_edge), Summarise(features.sides[0]), Summarise(features.sides[1]),
                           Summarise(features.laser)}};
  if (options.refine && !RefineCorner(model, turn, origin, &width, &r)) return fail("the rectangle fit did not converge");

  // Result, and how well the (refined) corner reproduces the four lines.
  const Eigen::Vector3d corner1(origin[0], origin[1], origin[2]);
  const Eigen::Vector3d corner2 = corner1 + width * r.col(0);
  out.face = Plane::ThroughPoint(r.col(2), corner1);
  out.corners = {corner1, corner2};
  out.edge_length_mm = width;
  out.camera_from_object.linear() = r;
  out.camera_from_object.translation() = 0.5 * (corner1 + corner2);
  const Eigen::Vector3d y = r.col(1);
  for (int s = 0; s < 2; ++s) {
    const Eigen::Vector3d& c = out.corners[s];
    // P5, P6: the sides met with the laser plane.
    const std::optional<Eigen::Vector3d> crossing = LinePlaneIntersection(c, y, laser);
    if (!crossing) return fail("the fitted rectangle's sides run parallel to the laser plane");
    out.crossings[s] = *crossing;
  }
  out.rms_px = ReprojectionRms(model, out.corners, out.crossings, y);
  if (out.rms_px > options.max_rms_px) {
    return fail("the edges and the laser line do not fit one flat rectangle (" + std::to_string(out.rms_px) +
                " px off); the face may be curved or an edge misdetected");
  }
  out.status = SlipStatus::kOk;
  out.reason.clear();
  return out;
}

}  // namespace monosl::slip
