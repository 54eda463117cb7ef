#include "monosl/core/laser_fan.h"

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>

#include "monosl/core/enum_names.h"
#include "monosl/core/error.h"
#include "monosl/core/geometry.h"

namespace monosl {

namespace {

constexpr std::initializer_list<EnumName<StripeDirection>> kDirectionNames = {{StripeDirection::kAcross, "across"},
                                                                              {StripeDirection::kDown, "down"}};

}  // namespace

const char* ToString(StripeDirection direction) { return NameOf(kDirectionNames, direction); }

StripeDirection StripeDirectionFromString(const std::string& name) {
  return ValueNamed(kDirectionNames, "stripe direction", name);
}

Eigen::Vector3d InPlaneDirectionTowardScene(const Plane& plane, const Eigen::Vector3d& axis) {
  Eigen::Vector3d w = plane.normal.cross(axis).normalized();
  if (w.z() < 0.0) w = -w;
  return w;
}

namespace {
constexpr double kFallbackDistanceMm = 200.0;
}  // namespace

StripeDirection StripeDirectionOf(const Eigen::Vector2d& along_image) {
  return std::abs(along_image.x()) >= std::abs(along_image.y()) ? StripeDirection::kAcross : StripeDirection::kDown;
}

double NominalDistanceAlongZ(const Eigen::Isometry3d& camera_from_laser) {
  // Closest approach of the lines O + s Z (laser Z axis) and t ẑ (optical axis).
  const Eigen::Vector3d o = camera_from_laser.translation();
  const Eigen::Vector3d z = camera_from_laser.linear().col(2);
  const Eigen::Vector3d c = Eigen::Vector3d::UnitZ();
  const double b = z.dot(c);
  const double denominator = 1.0 - b * b;
  double s;
  if (denominator < 1e-12) {
    s = kFallbackDistanceMm;  // Z parallel to the optical axis: they never meet
  } else {
    const double d = z.dot(o), e = c.dot(o);
    s = (b * e - d) / denominator;
  }
  return std::max(s, 1.0);
}

namespace {

// Direction the stripes run in the image at a point, for a laser axis direction.
Eigen::Vector2d ImageDirectionOf(const PinholeCamera& camera, const Eigen::Vector3d& point,
                                 const Eigen::Vector3d& axis) {
  const Eigen::Vector2d a = camera.Project(point);
  const Eigen::Vector2d b = camera.Project(point + axis);
  return b - a;
}

// Orients X so stripes run towards increasing image x (across) or y (down).
StripeDirection OrientAxis(const PinholeCamera& camera, const Eigen::Vector3d& point, Eigen::Vector3d* axis) {
  Eigen::Vector2d d = ImageDirectionOf(camera, point, *axis);
  if (!d.allFinite()) {
    // The working point is not in front of the camera; fall back to the ray geometry.
    d = axis->head<2>();
  }
  const StripeDirection direction = StripeDirectionOf(d);
  const double along = direction == StripeDirection::kAcross ? d.x() : d.y();
  if (along < 0.0) *axis = -*axis;
  return direction;
}

}  // namespace

FanFit FitFanToFrame(const std::vector<Plane>& planes, const Eigen::Isometry3d& camera_from_laser) {
  FanFit fit;
  const Eigen::Vector3d x = camera_from_laser.linear().col(0);
  const Eigen::Isometry3d laser_from_camera = camera_from_laser.inverse();
  for (const Plane& plane : planes) {
    const Plane in_laser = plane.TransformedBy(laser_from_camera);
    fit.worst_axis_angle_rad = std::max(fit.worst_axis_angle_rad, std::asin(std::min(1.0, std::abs(plane.normal.dot(x)))));
    // Distance of the plane from the axis over ±100 mm around the origin.
    const double at_origin = std::abs(in_laser.offset);
    const double slope = std::abs(in_laser.normal.x()) * 100.0;
    fit.worst_axis_distance_mm = std::max(fit.worst_axis_distance_mm, at_origin + slope);
    // In-plane direction perpendicular to X, towards the scene (+Z).
    Eigen::Vector3d w = in_laser.normal.cross(Eigen::Vector3d::UnitX());
    if (w.z() < 0.0) w = -w;
    fit.plane_angles_rad.push_back(std::atan2(w.y(), w.z()));
  }
  return fit;
}

LaserFrame DeriveLaserFrame(const PinholeCamera& camera, const std::vector<Plane>& planes,
                            std::optional<double> nominal_distance_mm) {
  if (planes.empty()) throw Error("laser fan: at least one laser plane is needed");
  LaserFrame frame;
  Eigen::Vector3d axis, origin, z_direction;

  if (planes.size() == 1) {
    const Plane& plane = planes.front();
    axis = plane.normal.cross(Eigen::Vector3d::UnitZ());
    if (axis.norm() < 1e-9) throw Error("laser fan: the laser plane is parallel to the image plane");
    axis.normalize();
    origin = plane.PointNearestOrigin();
    z_direction = InPlaneDirectionTowardScene(plane, axis);
  } else {
    // The shared axis is the direction orthogonal to every normal: the right
    // singular vector of the stacked normals with the smallest singular value.
    Eigen::MatrixXd normals(planes.size(), 3);
    Eigen::VectorXd offsets(planes.size());
    for (size_t i = 0; i < planes.size(); ++i) {
      normals.row(i) = planes[i].normal.transpose();
      offsets[i] = planes[i].offset;
    }
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(normals, Eigen::ComputeFullV);
    if (svd.singularValues()[1] < 1e-9) throw Error("laser fan: the laser planes are parallel and share no axis");
    axis = svd.matrixV().col(2).normalized();
    // Point on the axis nearest the camera centre: least squares over p ⟂ axis.
    Eigen::Matrix<double, 3, 2> basis;
    basis.col(0) = axis.unitOrthogonal();
    basis.col(1) = axis.cross(basis.col(0));
    const Eigen::Vector2d c = (normals * basis).jacobiSvd(Eigen::ComputeThinU | Eigen::ComputeThinV).solve(-offsets);
    origin = basis * c;

    // Middle of the fan: bisector of the two outermost planes.
    std::vector<Eigen::Vector3d> directions;
    for (const Plane& plane : planes) directions.push_back(InPlaneDirectionTowardScene(plane, axis));
    const Eigen::Vector3d reference = directions.front();
    const Eigen::Vector3d normal_of_fan = axis;
    auto angle_of = [&](const Eigen::Vector3d& w) {
      return std::atan2(reference.cross(w).dot(normal_of_fan), reference.dot(w));
    };
    auto [lowest, highest] = std::minmax_element(directions.begin(), directions.end(),
        [&](const Eigen::Vector3d& a, const Eigen::Vector3d& b) { return angle_of(a) < angle_of(b); });
    z_direction = (*lowest + *highest).normalized();
  }

  // Provisional frame (X sign unknown) to find the working point.
  Eigen::Isometry3d provisional = FrameFromAxes(origin, axis, z_direction);
  const double distance = nominal_distance_mm.value_or(NominalDistanceAlongZ(provisional));
  const Eigen::Vector3d working_point = origin + distance * provisional.linear().col(2);
  frame.stripe_direction = OrientAxis(camera, working_point, &axis);
  frame.camera_from_laser = FrameFromAxes(origin, axis, z_direction);

  const FanFit fit = FitFanToFrame(planes, frame.camera_from_laser);
  frame.plane_angles_rad = fit.plane_angles_rad;
  double sum = 0.0;
  const Eigen::Isometry3d laser_from_camera = frame.camera_from_laser.inverse();
  for (const Plane& plane : planes) {
    const Plane in_laser = plane.TransformedBy(laser_from_camera);
    for (double s : {-100.0, 0.0, 100.0}) {
      const double d = in_laser.SignedDistance(Eigen::Vector3d(s, 0.0, 0.0));
      sum += d * d;
    }
  }
  frame.axis_residual_mm = planes.size() == 1 ? 0.0 : std::sqrt(sum / (3.0 * planes.size()));
  return frame;
}

}  // namespace monosl
