#pragma once

#include <optional>
#include <string>

#include "monosl/slip/face_pose.h"

namespace monosl::slip {

// One frame's slip reading (thesis 4.2.2, 4.3.1).
struct SlipReading {
  int frame = 0;
  SlipStatus status = SlipStatus::kOk;
  std::string reason;
  bool measured = false;      // false: the numbers below are not set
  // Slip is the reference point's motion along the face (the first
  // frame's face plane): an object slipping in a gripper slides along its
  // contact faces. The point is taken where its viewing ray meets that
  // plane: the image places it along the face far better than a single
  // frame's pose places it in depth (the face's tilt comes from the sides'
  // perspective alone). The motion along the normal is reported apart, from
  // each frame's own pose, as it is far noisier at long range.
  double slip_mm = 0.0;          // along the face since the first frame
  double increment_mm = 0.0;     // along the face since the last measured frame
  double displacement_mm = 0.0;  // the whole 3D displacement since the first frame (thesis eq. 4-24)
  double normal_mm = 0.0;        // its part along the first frame's face normal (+ = away from the camera)
  double rotation_deg = 0.0;     // turn about the face normal since the first frame
  double edge_length_mm = 0.0;
  bool event = false;         // increment above the threshold: the gripper should raise its force
};

// Follows the object's reference point from frame to frame. The first
// measured frame is the reference; a frame without a pose leaves the state
// as it was, so the next increment spans the gap.
class SlipTracker {
 public:
  explicit SlipTracker(double threshold_mm = 0.5);  // throws monosl::Error unless > 0
  SlipReading Update(const FacePose& pose);
  void Reset();
  double threshold_mm() const { return threshold_mm_; }

 private:
  // The reference point where its viewing ray meets the first frame's face plane.
  Eigen::Vector3d OnFirstFace(const Eigen::Vector3d& point) const;

  double threshold_mm_;
  int frame_ = 0;
  std::optional<Eigen::Isometry3d> first_;
  Eigen::Vector3d previous_on_face_ = Eigen::Vector3d::Zero();
};

}  // namespace monosl::slip
