#include "monosl/surface/surface_measurement.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "monosl/core/error.h"
#include "monosl/core/geometry.h"
#include "monosl/core/option_check.h"
#include "monosl/core/statistics.h"
#include "monosl/stripe/extractor.h"

namespace monosl::surface {
namespace {

constexpr double kMaxScatterPx = 1.5;  // stripes scattering more than this many pixels (RMS) about their plane are not one plane
constexpr int kScatterSamples = 256;    // cloud points sampled to measure what a pixel moves a point

// How far one pixel of stripe position, across the stripe, moves a point of
// the cloud (mm, the median over a sample): the scale of what the stripes'
// own noise can do to the plane's residuals.
double PixelMm(const Sensor& sensor, const std::vector<CloudPoint>& cloud, const std::vector<Eigen::Isometry3d>& world_from_laser) {
  const bool across = sensor.stripe_direction() == StripeDirection::kAcross;
  const Eigen::Vector2d step = across ? Eigen::Vector2d(0, 0.5) : Eigen::Vector2d(0.5, 0);
  const size_t stride = std::max<size_t>(1, cloud.size() / kScatterSamples);
  std::vector<double> moves;
  for (size_t i = 0; i < cloud.size(); i += stride) {
    const CloudPoint& p = cloud[i];
    const Eigen::Isometry3d world_from_camera =
        (world_from_laser.empty() ? Eigen::Isometry3d::Identity() : world_from_laser[p.frame]) * sensor.laser_from_camera();
    const Eigen::Vector2d pixel = sensor.camera().Project(world_from_camera.inverse() * p.position);
    const Plane& laser_plane = sensor.laser_planes()[p.plane];
    const auto a = PixelOnPlane(sensor.camera(), pixel - step, laser_plane), b = PixelOnPlane(sensor.camera(), pixel + step, laser_plane);
    if (a && b) moves.push_back((*b - *a).norm());
  }
  return moves.empty() ? NAN : Median(std::move(moves));
}

// The plane's status once the stripes' own are known: a cloud that holds no
// point because the lines are undecided is ambiguous, not empty; stripes
// that do not lie on one plane (a line given the wrong laser plane, most
// often) are ambiguous, not a plane; a plane found outside the working
// range says so.
void JudgePlane(const Sensor& sensor, const SurfaceOptions& options, const std::vector<SurfaceFrame>& frames,
                const std::vector<CloudPoint>& cloud, const std::vector<Eigen::Isometry3d>& world_from_laser, PlaneEstimate* plane) {
  if (plane->status == PlaneStatus::kNoStripes) {
    for (const SurfaceFrame& f : frames) {
      if (f.stripe_status == stripe::StripeStatus::kAmbiguous) {
        plane->status = PlaneStatus::kAmbiguous;
        plane->reason = f.stripe_reason;
        return;
      }
    }
    for (const SurfaceFrame& f : frames) {
      if (!f.stripe_reason.empty()) plane->reason = f.stripe_reason;
    }
    return;
  }
  if (plane->status != PlaneStatus::kOk) return;
  const double pixel_mm = PixelMm(sensor, cloud, world_from_laser);
  if (plane->rms_mm > kMaxScatterPx * pixel_mm) {
    char text[320];
    std::snprintf(text, sizeof text,
                  "the %d stripes do not lie on one plane: they scatter %.3f mm RMS about the best one, %.1f px of stripe position "
                  "(at most %.1f px from the stripes' noise); a stripe's laser line is likely wrong, or the surface is not flat",
                  plane->stripes, plane->rms_mm, plane->rms_mm / pixel_mm, kMaxScatterPx);
    plane->status = PlaneStatus::kAmbiguous;
    plane->reason = text;
    return;
  }
  if (!options.check_working_range || !sensor.working_range()) return;
  for (const SurfaceFrame& f : frames) {
    if (f.points > 0 && !sensor.working_range()->Contains(f.depth_mm)) {
      char text[200];
      std::snprintf(text, sizeof text, "the surface is %.1f mm from the sensor, outside its working range %.0f–%.0f mm", f.depth_mm,
                    sensor.working_range()->min_mm, sensor.working_range()->max_mm);
      plane->status = PlaneStatus::kOutOfRange;
      plane->reason = text;
      return;
    }
  }
}

}  // namespace

void SurfaceOptions::Check() const {
  stripes.Check();
  plane.Check();
  if (grid) grid->Check();
  OptionCheck("surface options").Rule(!landing || grid, "grid", "set when a landing judgement is asked for");
  if (landing) landing->Check();
}

Eigen::Isometry3d GridFromCloud(const Eigen::Vector3d& axis) {
  const Eigen::Vector3d z = axis.normalized();
  Eigen::Vector3d x = Eigen::Vector3d::UnitX() - Eigen::Vector3d::UnitX().dot(z) * z;
  if (x.norm() < 1e-6) x = Eigen::Vector3d::UnitY() - Eigen::Vector3d::UnitY().dot(z) * z;
  x.normalize();
  Eigen::Matrix3d r;
  r.row(0) = x.transpose();
  r.row(1) = z.cross(x).transpose();
  r.row(2) = z.transpose();
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = r;
  return t;
}

std::vector<Eigen::Isometry3d> PosesForImages(const std::vector<FramePose>& poses, const std::vector<std::string>& images) {
  if (poses.size() != images.size()) {
    throw Error("surface: " + std::to_string(poses.size()) + " poses for " + std::to_string(images.size()) + " images; give one pose per image");
  }
  std::vector<Eigen::Isometry3d> out;
  for (size_t k = 0; k < images.size(); ++k) {
    const std::string name = std::filesystem::path(images[k]).filename().string();
    Eigen::Isometry3d pose = poses[k].world_from_laser;
    for (const FramePose& p : poses) {
      if (std::filesystem::path(p.image).filename().string() == name) pose = p.world_from_laser;
    }
    out.push_back(pose);
  }
  return out;
}

SurfaceMeasurement MeasureSurface(const Sensor& sensor, const std::vector<cv::Mat>& images, const std::vector<cv::Mat>& backgrounds,
                                  const std::vector<Eigen::Isometry3d>& world_from_laser, const SurfaceOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  options.Check();
  if (images.empty()) throw Error("surface: no images to measure");
  if (!backgrounds.empty() && backgrounds.size() != images.size()) throw Error("surface: give one laser-off image per image, or none");
  if (!world_from_laser.empty() && world_from_laser.size() != images.size()) throw Error("surface: give one pose per image, or none");
  SurfaceMeasurement m;
  const stripe::StripeExtractor extractor(options.stripes, &sensor);
  for (size_t k = 0; k < images.size(); ++k) {
    const stripe::StripeResult stripes = extractor.Extract(images[k], backgrounds.empty() ? cv::Mat() : backgrounds[k]);
    const std::vector<CloudPoint> points = StripeCloud(sensor, stripes, static_cast<int>(k));
    SurfaceFrame frame;
    frame.stripe_status = stripes.status;
    frame.stripe_reason = stripes.reason;
    frame.points = static_cast<int>(points.size());
    std::vector<double> depths;
    for (const CloudPoint& p : points) depths.push_back(p.position.z());
    frame.depth_mm = Median(depths);
    m.frames.push_back(frame);
    AddToCloud(points, world_from_laser.empty() ? Eigen::Isometry3d::Identity() : world_from_laser[k], &m.cloud);
  }
  m.plane = EstimatePlane(m.cloud, options.plane);
  JudgePlane(sensor, options, m.frames, m.cloud, world_from_laser, &m.plane);
  if (options.grid && m.cloud.size() >= 3) {
    // Heights along −axis (towards the sensor) over the plane square to it.
    const Eigen::Isometry3d grid_from_cloud = GridFromCloud(options.plane.reference_axis);
    std::vector<Eigen::Vector3d> points;
    for (const CloudPoint& p : m.cloud) {
      Eigen::Vector3d q = grid_from_cloud * p.position;
      q.z() = -q.z();
      points.push_back(q);
    }
    m.grid = FitHeightGrid(points, *options.grid);
    if (options.landing) m.landing = AssessLanding(*m.grid, *options.landing);
  }
  m.milliseconds = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return m;
}

}  // namespace monosl::surface
