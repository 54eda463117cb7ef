#include "monosl/slip/slip_tracker.h"

#include <cmath>

#include "monosl/core/error.h"
#include "monosl/core/units.h"

namespace monosl::slip {

SlipTracker::SlipTracker(double threshold_mm) : threshold_mm_(threshold_mm) {
  if (!(threshold_mm > 0) || !std::isfinite(threshold_mm)) {
    throw Error("slip: the event threshold must be a positive number of millimetres (the thesis uses 0.5)");
  }
}

void SlipTracker::Reset() {
  frame_ = 0;
  first_.reset();
}

SlipReading SlipTracker::Update(const FacePose& pose) {
  SlipReading reading;
  reading.frame = frame_++;
  reading.status = pose.status;
  reading.reason = pose.reason;
  if (!pose.ok()) return reading;
  const Eigen::Isometry3d& now = pose.camera_from_object;
  if (!first_) {
    first_ = now;
    previous_on_face_ = now.translation();
  }
  const Eigen::Vector3d normal = first_->linear().col(2);
  auto along_face = [&](const Eigen::Vector3d& v) { return (v - v.dot(normal) * normal).norm(); };
  const Eigen::Vector3d on_face = OnFirstFace(now.translation());
  const Eigen::Vector3d moved = now.translation() - first_->translation();
  reading.measured = true;
  reading.slip_mm = along_face(on_face - first_->translation());
  reading.increment_mm = along_face(on_face - previous_on_face_);
  reading.displacement_mm = moved.norm();
  reading.normal_mm = moved.dot(normal);
  // The edge direction now, in the first frame's face plane, against the first edge direction.
  const Eigen::Vector3d x0 = first_->linear().col(0), x = now.linear().col(0);
  reading.rotation_deg = std::atan2(x0.cross(x).dot(normal), x0.dot(x)) * kDegPerRad;
  reading.edge_length_mm = pose.edge_length_mm;
  reading.event = reading.increment_mm > threshold_mm_;
  previous_on_face_ = on_face;
  return reading;
}

Eigen::Vector3d SlipTracker::OnFirstFace(const Eigen::Vector3d& point) const {
  const Eigen::Vector3d normal = first_->linear().col(2);
  const double along_ray = normal.dot(point);
  // A ray grazing the plane (cannot happen with a face the laser and camera both see) keeps the point.
  if (std::abs(along_ray) < 1e-9 * point.norm()) return point;
  return point * (normal.dot(first_->translation()) / along_ray);
}

}  // namespace monosl::slip
