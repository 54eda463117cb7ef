// monosl surface — plane angle and distance, height grid, landing site.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>

#include "cli_util.h"
#include "monosl/core/image_file.h"
#include "monosl/io/status_names.h"
#include "monosl/io/surface_output.h"
#include "monosl/stripe/extractor.h"
#include "monosl/surface/height_grid.h"
#include "monosl/surface/landing.h"
#include "monosl/surface/plane_estimate.h"
#include "monosl/surface/point_cloud.h"
#include "monosl/surface/poses.h"

namespace monosl::cli {
namespace {

struct SurfaceCliOptions {
  std::vector<std::string> images;
  std::vector<std::string> backgrounds;
  std::string sensor = "thesis";
  std::string poses;
  std::string ply, grid_tiff, grid_png, grid_mesh;
  std::string reference_axis = "0,0,1";
  double cell = 1.0, stiffness = 1.0;
  std::optional<double> footprint;
  double max_slope = 10.0, max_roughness = 5.0, max_step = 20.0;
  bool json = false;
};

// The frame the grid is made in: Z along the reference axis.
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

void Run(const SurfaceCliOptions& o) {
  const auto start = std::chrono::steady_clock::now();
  const Sensor sensor = LoadSensorArgument(o.sensor);
  const std::vector<double> axis_values = ParseNumberList(o.reference_axis, "--reference-axis", 3);
  const Eigen::Vector3d axis(axis_values[0], axis_values[1], axis_values[2]);
  if (!o.backgrounds.empty() && o.backgrounds.size() != o.images.size()) throw Error("give one --background per image");
  std::vector<surface::FramePose> poses;
  if (!o.poses.empty()) {
    poses = surface::ReadPoses(o.poses);
    if (poses.size() != o.images.size()) {
      throw Error(o.poses + ": " + std::to_string(poses.size()) + " poses for " + std::to_string(o.images.size()) + " images");
    }
  }
  const stripe::StripeExtractor extractor({}, &sensor);
  std::vector<surface::CloudPoint> cloud;
  nlohmann::json frames = nlohmann::json::array();
  for (size_t k = 0; k < o.images.size(); ++k) {
    const cv::Mat image = ReadImage(o.images[k]);
    const cv::Mat background = o.backgrounds.empty() ? cv::Mat() : ReadImage(o.backgrounds[k]);
    const stripe::StripeResult stripes = extractor.Extract(image, background);
    const auto points = surface::StripeCloud(sensor, stripes, static_cast<int>(k));
    Eigen::Isometry3d world_from_laser = Eigen::Isometry3d::Identity();
    if (!poses.empty()) {
      // Poses are matched to images by file name, else taken in order.
      const std::string name = std::filesystem::path(o.images[k]).filename().string();
      world_from_laser = poses[k].world_from_laser;
      for (const auto& p : poses) {
        if (std::filesystem::path(p.image).filename().string() == name) world_from_laser = p.world_from_laser;
      }
    }
    surface::AddToCloud(points, world_from_laser, &cloud);
    frames.push_back({{"image", o.images[k]}, {"stripe_status", io::ToString(stripes.status)}, {"points", points.size()}});
  }
  surface::PlaneEstimateOptions plane_options;
  plane_options.reference_axis = axis;
  const surface::PlaneEstimate plane = surface::EstimatePlane(cloud, plane_options);
  nlohmann::json out = io::PlaneToJson(plane);
  out["frames"] = frames;
  if (!o.ply.empty()) io::WriteCloudPly(o.ply, cloud);

  const bool want_grid = !o.grid_tiff.empty() || !o.grid_png.empty() || !o.grid_mesh.empty() || o.footprint.has_value();
  std::optional<surface::LandingAssessment> landing;
  if (want_grid && cloud.size() >= 3) {
    // Heights along −axis (towards the sensor) over the plane square to it.
    const Eigen::Isometry3d grid_from_cloud = GridFromCloud(axis);
    std::vector<Eigen::Vector3d> points;
    for (const auto& p : cloud) {
      Eigen::Vector3d q = grid_from_cloud * p.position;
      q.z() = -q.z();
      points.push_back(q);
    }
    surface::HeightGridOptions grid_options;
    grid_options.cell_mm = o.cell;
    grid_options.stiffness = o.stiffness;
    const surface::HeightGrid grid = surface::FitHeightGrid(points, grid_options);
    if (!o.grid_tiff.empty()) io::WriteGridTiff(o.grid_tiff, grid);
    if (!o.grid_png.empty()) io::WriteGridPng(o.grid_png, grid);
    if (!o.grid_mesh.empty()) io::WriteGridMeshPly(o.grid_mesh, grid);
    out["grid"] = io::GridToJson(grid);
    if (o.footprint) {
      surface::LandingOptions landing_options;
      landing_options.footprint_mm = *o.footprint;
      landing_options.max_slope_deg = o.max_slope;
      landing_options.max_roughness_mm = o.max_roughness;
      landing_options.max_step_mm = o.max_step;
      landing_options.up = Eigen::Vector3d::UnitZ();  // heights grow towards the sensor
      landing = surface::AssessLanding(grid, landing_options);
      out["landing"] = io::LandingToJson(*landing);
    }
  }
  out["milliseconds"] = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  if (o.json) {
    PrintJson(out);
    return;
  }
  if (plane.status == surface::PlaneStatus::kOk) {
    std::printf("plane at %.3f° to the reference axis, %.3f mm away (range %.3f mm along it), flatness rms %.3f mm, peak %.3f mm\n",
                plane.angle_deg, plane.distance_mm, plane.range_mm, plane.rms_mm, plane.peak_mm);
    std::printf("  %d points on %d stripes of %zu image(s), %d inliers\n", plane.points, plane.stripes, o.images.size(), plane.inliers);
  } else {
    std::printf("no plane: %s — %s\n", io::ToString(plane.status), plane.reason.c_str());
  }
  if (landing) std::printf("landing site: %s — %s\n", io::ToString(landing->verdict), landing->reason.c_str());
}

}  // namespace

void AddSurfaceCommand(CLI::App& app) {
  auto o = std::make_shared<SurfaceCliOptions>();
  CLI::App* command = app.add_subcommand("surface", "Measure a surface: plane angle and distance, height grid, landing site");
  command->add_option("images", o->images, "image(s); several are fused with --poses")->required();
  command->add_option("--sensor", o->sensor, "sensor.yaml or a built-in sensor")->capture_default_str();
  command->add_option("--background", o->backgrounds, "laser-off image to subtract (repeat once per image)")
      ->expected(1)
      ->allow_extra_args(false)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  command->add_option("--poses", o->poses, "CSV of the sensor's pose per image (docs/formats.md), to fuse frames");
  command->add_option("--reference-axis", o->reference_axis, "direction the angle is measured from, x,y,z (default laser Z)")
      ->capture_default_str();
  command->add_option("--ply", o->ply, "write the point cloud (PLY)");
  command->add_option("--grid", o->grid_tiff, "write the height grid as a 32-bit float TIFF");
  command->add_option("--grid-png", o->grid_png, "write the height grid as a colour PNG");
  command->add_option("--grid-mesh", o->grid_mesh, "write the height grid as a PLY mesh");
  command->add_option("--cell", o->cell, "grid cell (mm)")->capture_default_str();
  command->add_option("--stiffness", o->stiffness, "grid stiffness τ (thesis eq. 6-9, relative)")->capture_default_str();
  command->add_option("--footprint", o->footprint, "landing-site footprint side (mm): assess the ground within it");
  command->add_option("--max-slope", o->max_slope, "landing: steepest safe slope (deg)")->capture_default_str();
  command->add_option("--max-roughness", o->max_roughness, "landing: roughest safe ground, RMS (mm)")->capture_default_str();
  command->add_option("--max-step", o->max_step, "landing: largest safe step (mm)")->capture_default_str();
  command->add_flag("--json", o->json, "print one JSON object");
  command->callback([o] { Run(*o); });
}

}  // namespace monosl::cli
