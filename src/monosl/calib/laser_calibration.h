#pragma once

#include <Eigen/Geometry>
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "monosl/calib/calibration_target.h"
#include "monosl/calib/laser_lines.h"
#include "monosl/calib/rectangle_target.h"
#include "monosl/core/sensor.h"
#include "monosl/stripe/stripe_types.h"

namespace monosl::calib {

struct LaserCalibrationOptions {
  int lines = 0;                             // laser lines; 0 = the count most poses show
  std::optional<double> line_spacing_deg;    // known from the laser's datasheet: held fixed in the refinement
  std::optional<WorkingRange> working_range; // written to the sensor file
  double min_tilt_spread_deg = 10.0;         // the target planes must differ by at least this between poses
  int min_poses = 3;
  bool refine = true;                        // the joint refinement of the fan, targets and all
  int stripe_step = 3;                       // use every n-th stripe point in the refinement
  stripe::StripeOptions stripes;
  void Check() const;
};

// One pose of a flat calibration target.
struct TargetView {
  std::string name;
  bool used = false;
  std::string reason;  // why not
  Eigen::Isometry3d camera_from_target = Eigen::Isometry3d::Identity();
  // What pins the target's pose in the image: rectangle edge points (image
  // pixels, per side, with the side's ends in the target frame), or
  // chessboard corners with their board points.
  std::vector<std::array<Eigen::Vector3d, 2>> edge_sides;
  std::vector<std::vector<Eigen::Vector2d>> edge_points;
  std::vector<Eigen::Vector2d> corners;
  std::vector<Eigen::Vector3d> corner_points;
  std::vector<LineGroup> lines;  // the laser lines seen on the target
  std::vector<int> line_plane;   // laser plane index of each line (-1: not decided)
};

struct PlaneReport {
  int plane = 0;
  int points = 0;
  double rms_mm = 0.0;  // distance of the target points from the plane
  double rms_px = 0.0;  // image distance of the stripe points from the predicted stripes
  double angle_to_next_deg = 0.0;
};

struct LaserCalibrationResult {
  Sensor sensor;
  std::vector<PlaneReport> planes;
  std::vector<TargetView> views;
  double tilt_spread_deg = 0.0;
  std::vector<std::string> warnings;
};

// Camera–laser calibration from laser-on/laser-off pairs of a dark rectangle
// of known size on a light plane (thesis 2.3): per pair the target's pose
// from the rectangle, the laser lines on the target, their points on the
// target plane; a robust plane per line; then the joint refinement. Throws
// monosl::Error when it cannot calibrate, saying what each pose lacks.
LaserCalibrationResult CalibrateLaserWithRectangle(const PinholeCamera& camera,
                                                   const std::vector<std::pair<cv::Mat, cv::Mat>>& pairs,
                                                   const std::vector<std::string>& names, double width_mm,
                                                   double height_mm, const LaserCalibrationOptions& options);

// The same with a chessboard or a circle grid: the laser stripes cross the
// target in the same image (a laser-off image is optional, one per image or
// none; with one, the target is found on it). Stripe points off the target
// are left out.
LaserCalibrationResult CalibrateLaserWithTarget(const PinholeCamera& camera, const std::vector<cv::Mat>& images,
                                                const std::vector<cv::Mat>& laser_off, const std::vector<std::string>& names,
                                                const CalibrationTarget& target, const LaserCalibrationOptions& options);

// From target views whose poses and laser lines are known.
LaserCalibrationResult CalibrateLaserFromViews(const PinholeCamera& camera, std::vector<TargetView> views,
                                               const LaserCalibrationOptions& options);

}  // namespace monosl::calib
