#include "monosl/calib/laser_refinement.h"

#include <ceres/ceres.h>
#include <ceres/rotation.h>
#include <Eigen/Geometry>
#include <cmath>

#include "monosl/calib/target_residuals.h"
#include "monosl/core/laser_fan.h"
#include "monosl/core/units.h"

namespace monosl::calib {
namespace {

// Where the stripe point's ray meets the target plane, moved within the
// target plane onto the laser plane (n·X = n·o): the residual is the image
// distance between the two, in pixels.
template <typename T>
void StripeResidual(const Eigen::Matrix<T, 3, 1>& n, const T& offset, const T* target_r, const T* target_t,
                    const Eigen::Vector2d& ray, double scale, T* residual) {
  const T z[3] = {T(0), T(0), T(1)};
  T nt_raw[3];
  ceres::AngleAxisRotatePoint(target_r, z, nt_raw);
  const Eigen::Matrix<T, 3, 1> nt(nt_raw[0], nt_raw[1], nt_raw[2]), ot(target_t[0], target_t[1], target_t[2]);
  const Eigen::Matrix<T, 3, 1> r(T(ray.x()), T(ray.y()), T(1));
  const Eigen::Matrix<T, 3, 1> q = (nt.dot(ot) / nt.dot(r)) * r;
  const Eigen::Matrix<T, 3, 1> line = n.cross(nt);
  Eigen::Matrix<T, 3, 1> m = nt.cross(line);
  m /= m.norm();
  const T distance = n.dot(q) + offset;
  const Eigen::Matrix<T, 3, 1> moved = q - (distance / n.dot(m)) * m;
  residual[0] = T(scale) * (moved.x() / moved.z() - T(ray.x()));
  residual[1] = T(scale) * (moved.y() / moved.z() - T(ray.y()));
}

// A plane of the fan: angle θ about the laser X axis; the fan's pose as a
// quaternion and a translation in the plane square to the initial X axis.
// Calls visit(view index, plane index, undistorted ray) for every
// `step`-th stripe point of every used view whose line has a plane.
template <typename Visit>
void ForEachStripeSample(const PinholeCamera& camera, const std::vector<TargetView>& views, int step, Visit visit) {
  for (size_t k = 0; k < views.size(); ++k) {
    const TargetView& v = views[k];
    if (!v.used) continue;
    for (size_t g = 0; g < v.lines.size(); ++g) {
      const int plane = v.line_plane[g];
      if (plane < 0) continue;
      for (size_t i = 0; i < v.lines[g].pixels.size(); i += std::max(1, step)) {
        if (const auto ray = camera.Undistort(v.lines[g].pixels[i])) visit(k, plane, *ray);
      }
    }
  }
}

struct FanStripe {
  Eigen::Vector2d ray;
  Eigen::Vector3d origin, e1, e2;
  double scale, spacing;  // with `known_spacing`: θ = θ₀ + spacing·index, else θ is its own parameter
  int index;
  bool known_spacing;
  template <typename T>
  bool operator()(const T* quaternion, const T* shift, const T* theta, const T* target_r, const T* target_t, T* residual) const {
    const Eigen::Map<const Eigen::Quaternion<T>> q(quaternion);
    const T angle = known_spacing ? theta[0] + T(spacing * index) : theta[0];
    const Eigen::Matrix<T, 3, 1> n_laser(T(0), ceres::cos(angle), -ceres::sin(angle));
    const Eigen::Matrix<T, 3, 1> n = q * n_laser;
    const Eigen::Matrix<T, 3, 1> o = origin.cast<T>() + shift[0] * e1.cast<T>() + shift[1] * e2.cast<T>();
    StripeResidual<T>(n, -n.dot(o), target_r, target_t, ray, scale, residual);
    return true;
  }
};

// A single free plane: unit normal (sphere manifold) and offset.
struct FreePlaneStripe {
  Eigen::Vector2d ray;
  double scale;
  template <typename T>
  bool operator()(const T* normal, const T* offset, const T* target_r, const T* target_t, T* residual) const {
    const Eigen::Matrix<T, 3, 1> n(normal[0], normal[1], normal[2]);
    StripeResidual<T>(n, offset[0], target_r, target_t, ray, scale, residual);
    return true;
  }
};

struct TargetParameters {
  double rotation[3];
  double translation[3];
};

// The laser's parameters in the refinement: with two planes or more the fan
// (a laser frame turned by `quaternion`, its origin shifted in its YZ plane,
// and an angle per plane, or one angle and a fixed spacing); with one plane,
// the plane itself.
struct FanParameters {
  std::vector<double> theta;
  double quaternion[4] = {0, 0, 0, 1}, shift[2] = {0, 0};
  double normal[3] = {0, 0, 1}, offset = 0;
  Eigen::Vector3d origin, e1, e2;
  double spacing = -1.0;  // rad between neighbouring planes when held fixed
  bool fan() const { return theta.size() >= 2; }
};

std::vector<TargetParameters> TargetParametersOf(const std::vector<TargetView>& views) {
  std::vector<TargetParameters> targets(views.size());
  for (size_t k = 0; k < views.size(); ++k) {
    const Eigen::AngleAxisd aa(views[k].camera_from_target.linear());
    const Eigen::Vector3d r = aa.angle() * aa.axis();
    for (int i = 0; i < 3; ++i) {
      targets[k].rotation[i] = r[i];
      targets[k].translation[i] = views[k].camera_from_target.translation()[i];
    }
  }
  return targets;
}

// The targets' own evidence: their edge points and corners.
void AddTargetEvidence(const PinholeCamera& camera, const std::vector<TargetView>& views, std::vector<TargetParameters>* targets,
                       ceres::Problem* problem) {
  const double f = camera.fx();
  for (size_t k = 0; k < views.size(); ++k) {
    const TargetView& v = views[k];
    if (!v.used) continue;
    TargetParameters& t = (*targets)[k];
    for (size_t side = 0; side < v.edge_points.size(); ++side) {
      for (const Eigen::Vector2d& p : v.edge_points[side]) {
        const auto n = camera.Undistort(p);
        if (!n) continue;
        problem->AddResidualBlock(new ceres::AutoDiffCostFunction<EdgeResidual, 1, 3, 3>(
                                      new EdgeResidual(*n, v.edge_sides[side][0], v.edge_sides[side][1], f)),
                                  new ceres::HuberLoss(1.0), t.rotation, t.translation);
      }
    }
    for (size_t c = 0; c < v.corners.size(); ++c) {
      const auto n = camera.Undistort(v.corners[c]);
      if (!n) continue;
      problem->AddResidualBlock(new ceres::AutoDiffCostFunction<CornerResidual, 2, 3, 3>(new CornerResidual(*n, v.corner_points[c], f)),
                                new ceres::HuberLoss(1.0), t.rotation, t.translation);
    }
  }
}

FanParameters InitialFan(const PinholeCamera& camera, const std::vector<Plane>& initial, const LaserCalibrationOptions& options) {
  FanParameters fan;
  const int n_planes = static_cast<int>(initial.size());
  fan.spacing = options.line_spacing_deg ? *options.line_spacing_deg * kRadPerDeg : -1.0;
  if (n_planes < 2) {
    for (int i = 0; i < 3; ++i) fan.normal[i] = initial[0].normal[i];
    fan.offset = initial[0].offset;
    fan.theta.assign(n_planes, 0.0);
    return fan;
  }
  const LaserFrame frame = DeriveLaserFrame(camera, initial);
  const Eigen::Quaterniond q(frame.camera_from_laser.linear());
  fan.quaternion[0] = q.x();
  fan.quaternion[1] = q.y();
  fan.quaternion[2] = q.z();
  fan.quaternion[3] = q.w();
  fan.origin = frame.camera_from_laser.translation();
  fan.e1 = frame.camera_from_laser.linear().col(1);
  fan.e2 = frame.camera_from_laser.linear().col(2);
  fan.theta.assign(frame.plane_angles_rad.begin(), frame.plane_angles_rad.begin() + n_planes);
  if (fan.spacing >= 0 && fan.theta[n_planes - 1] < fan.theta[0]) fan.spacing = -fan.spacing;  // the datasheet gives a size, the fan a sense
  if (options.line_spacing_deg) {
    // Fit the known spacing to the measured fan: θ_i = θ₀ + spacing·i.
    double mean = 0;
    for (int i = 0; i < n_planes; ++i) mean += fan.theta[i] - fan.spacing * i;
    fan.theta[0] = mean / n_planes;
  }
  return fan;
}

// The stripe points, each on its plane and its target; returns the count per plane.
std::vector<int> AddStripeEvidence(const PinholeCamera& camera, const std::vector<TargetView>& views, const LaserCalibrationOptions& options,
                                   FanParameters* fan, std::vector<TargetParameters>* targets, ceres::Problem* problem) {
  const double f = camera.fx();
  std::vector<int> counts(fan->theta.size(), 0);
  const bool known = options.line_spacing_deg.has_value();
  ForEachStripeSample(camera, views, options.stripe_step, [&](size_t k, int plane, const Eigen::Vector2d& ray) {
    ++counts[plane];
    TargetParameters& t = (*targets)[k];
    if (fan->fan()) {
      double* angle = known ? &fan->theta[0] : &fan->theta[plane];
      problem->AddResidualBlock(new ceres::AutoDiffCostFunction<FanStripe, 2, 4, 2, 1, 3, 3>(
                                    new FanStripe{ray, fan->origin, fan->e1, fan->e2, f, fan->spacing, plane, known}),
                                new ceres::HuberLoss(1.0), fan->quaternion, fan->shift, angle, t.rotation, t.translation);
    } else {
      problem->AddResidualBlock(new ceres::AutoDiffCostFunction<FreePlaneStripe, 2, 3, 1, 3, 3>(new FreePlaneStripe{ray, f}),
                                new ceres::HuberLoss(1.0), fan->normal, &fan->offset, t.rotation, t.translation);
    }
  });
  if (fan->fan()) {
    problem->SetManifold(fan->quaternion, new ceres::EigenQuaternionManifold);
    // Turning the laser frame about X and every θ the other way changes
    // nothing: hold the first angle.
    if (problem->HasParameterBlock(&fan->theta[0])) problem->SetParameterBlockConstant(&fan->theta[0]);
  } else {
    problem->SetManifold(fan->normal, new ceres::SphereManifold<3>);
  }
  return counts;
}

void StoreTargetPoses(const std::vector<TargetParameters>& targets, std::vector<TargetView>* views) {
  for (size_t k = 0; k < views->size(); ++k) {
    const Eigen::Vector3d r(targets[k].rotation[0], targets[k].rotation[1], targets[k].rotation[2]);
    TargetView& v = (*views)[k];
    v.camera_from_target.linear() = r.norm() > 0 ? Eigen::AngleAxisd(r.norm(), r.normalized()).toRotationMatrix() : Eigen::Matrix3d::Identity();
    v.camera_from_target.translation() = Eigen::Vector3d(targets[k].translation[0], targets[k].translation[1], targets[k].translation[2]);
  }
}

std::vector<Plane> PlanesOf(const FanParameters& fan, const LaserCalibrationOptions& options) {
  if (!fan.fan()) return {Plane{Eigen::Vector3d(fan.normal[0], fan.normal[1], fan.normal[2]).normalized(), fan.offset}};
  std::vector<Plane> planes;
  const Eigen::Quaterniond q(fan.quaternion[3], fan.quaternion[0], fan.quaternion[1], fan.quaternion[2]);
  const Eigen::Vector3d o = fan.origin + fan.shift[0] * fan.e1 + fan.shift[1] * fan.e2;
  for (size_t i = 0; i < fan.theta.size(); ++i) {
    const double angle = options.line_spacing_deg ? fan.theta[0] + fan.spacing * static_cast<double>(i) : fan.theta[i];
    planes.push_back(Plane::ThroughPoint(q * Eigen::Vector3d(0, std::cos(angle), -std::sin(angle)), o));
  }
  return planes;
}

// The image residual of each plane's stripe points (RMS, px).
std::vector<double> StripeRmsPx(const PinholeCamera& camera, const std::vector<TargetView>& views, const std::vector<Plane>& planes,
                                const std::vector<TargetParameters>& targets, const std::vector<int>& counts, int stripe_step) {
  std::vector<double> sum2(planes.size(), 0.0), rms(planes.size(), 0.0);
  ForEachStripeSample(camera, views, stripe_step, [&](size_t k, int plane, const Eigen::Vector2d& ray) {
    double residual[2];
    StripeResidual<double>(planes[plane].normal, planes[plane].offset, targets[k].rotation, targets[k].translation, ray, camera.fx(),
                           residual);
    sum2[plane] += residual[0] * residual[0] + residual[1] * residual[1];
  });
  for (size_t i = 0; i < planes.size(); ++i) rms[i] = counts[i] ? std::sqrt(sum2[i] / counts[i]) : 0.0;
  return rms;
}

}  // namespace

std::vector<Plane> RefineLaser(const PinholeCamera& camera, const std::vector<Plane>& initial, std::vector<TargetView>* views,
                               const LaserCalibrationOptions& options, std::vector<double>* rms_px_per_plane) {
  ceres::Problem problem;
  std::vector<TargetParameters> targets = TargetParametersOf(*views);
  AddTargetEvidence(camera, *views, &targets, &problem);
  FanParameters fan = InitialFan(camera, initial, options);
  const std::vector<int> counts = AddStripeEvidence(camera, *views, options, &fan, &targets, &problem);

  ceres::Solver::Options solver;
  solver.linear_solver_type = ceres::DENSE_SCHUR;
  solver.max_num_iterations = 100;
  solver.function_tolerance = 1e-12;
  solver.parameter_tolerance = 1e-12;
  ceres::Solver::Summary summary;
  ceres::Solve(solver, &problem, &summary);

  StoreTargetPoses(targets, views);
  const std::vector<Plane> planes = PlanesOf(fan, options);
  *rms_px_per_plane = StripeRmsPx(camera, *views, planes, targets, counts, options.stripe_step);
  return planes;
}

}  // namespace monosl::calib
