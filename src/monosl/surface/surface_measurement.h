#pragma once

#include <Eigen/Geometry>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "monosl/core/sensor.h"
#include "monosl/stripe/stripe_types.h"
#include "monosl/surface/height_grid.h"
#include "monosl/surface/landing.h"
#include "monosl/surface/plane_estimate.h"
#include "monosl/surface/point_cloud.h"
#include "monosl/surface/poses.h"

namespace monosl::surface {

struct SurfaceOptions {
  stripe::StripeOptions stripes;
  PlaneEstimateOptions plane;
  bool check_working_range = true;         // a plane whose stripes lie outside the working range → out_of_range
  std::optional<HeightGridOptions> grid;   // also fit a height grid
  std::optional<LandingOptions> landing;   // also judge a landing site (needs `grid`)
  void Check() const;
};

// One image's part in a surface measurement.
struct SurfaceFrame {
  stripe::StripeStatus stripe_status = stripe::StripeStatus::kOk;
  std::string stripe_reason;
  int points = 0;
  double depth_mm = 0.0;  // median distance of its stripe points along laser Z
};

struct SurfaceMeasurement {
  PlaneEstimate plane;
  std::vector<CloudPoint> cloud;  // the common frame: the first image's laser frame, or the poses' frame
  std::vector<SurfaceFrame> frames;
  std::optional<HeightGrid> grid;            // heights along −reference axis over the plane square to it
  std::optional<LandingAssessment> landing;
  double milliseconds = 0.0;
};

// Plane angle and distance, fused clouds, a height grid and a landing
// verdict from one or several images (thesis 6.1–6.3). `world_from_laser`
// is empty (one view, or views in one place) or one pose per image. A plane
// that cannot be trusted gets a status: no_stripes, ambiguous (the laser
// lines are not decided, with the stripes' reason), too_few_points,
// one_stripe, out_of_range. Throws monosl::Error for unusable images.
SurfaceMeasurement MeasureSurface(const Sensor& sensor, const std::vector<cv::Mat>& images, const std::vector<cv::Mat>& backgrounds,
                                  const std::vector<Eigen::Isometry3d>& world_from_laser, const SurfaceOptions& options);

// The pose of each image: matched to the poses by file name, else taken in order.
// Throws monosl::Error when the counts differ.
std::vector<Eigen::Isometry3d> PosesForImages(const std::vector<FramePose>& poses, const std::vector<std::string>& images);

// The frame a height grid is made in: Z along the reference axis, X as near laser X as it can be.
Eigen::Isometry3d GridFromCloud(const Eigen::Vector3d& reference_axis);

}  // namespace monosl::surface
