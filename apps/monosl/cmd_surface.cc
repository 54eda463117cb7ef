// monosl surface — plane angle and distance, height grid, landing site.
#include <cstdio>
#include <memory>

#include "cli_util.h"
#include "monosl/core/file_checks.h"
#include "frame_stream.h"
#include "monosl/core/image_file.h"
#include "monosl/io/status_names.h"
#include "monosl/io/surface_output.h"
#include "monosl/surface/surface_measurement.h"

namespace monosl::cli {
namespace {

struct SurfaceCliOptions {
  std::vector<std::string> images;
  std::vector<std::string> backgrounds;
  std::string sensor = "thesis";
  std::string poses;
  std::string ply, grid_tiff, grid_png, grid_mesh, grid_edges;
  std::string smoothing = "robust";
  std::string reference_axis = "0,0,1";
  double cell = 1.0, stiffness = 1.0;
  std::optional<double> footprint;
  double max_slope = 10.0, max_roughness = 5.0, max_step = 20.0;
  bool no_range_check = false;
  bool json = false;
  bool each = false;
  StreamOptions stream;  // --threads, --source, --max-frames, --duration
};

surface::SurfaceOptions ToOptions(const SurfaceCliOptions& o) {
  surface::SurfaceOptions s;
  const std::vector<double> axis = ParseNumberList(o.reference_axis, "--reference-axis", 3);
  s.plane.reference_axis = Eigen::Vector3d(axis[0], axis[1], axis[2]);
  s.check_working_range = !o.no_range_check;
  const surface::GridSmoothing smoothing = surface::GridSmoothingFromString(o.smoothing);
  surface::HeightGridOptions grid;
  grid.cell_mm = o.cell;
  grid.stiffness = o.stiffness;
  grid.smoothing = smoothing;
  grid.Check();  // also where no grid is asked for: a value out of range is a mistake all the same
  if (!o.grid_tiff.empty() || !o.grid_png.empty() || !o.grid_mesh.empty() || !o.grid_edges.empty() || o.footprint) s.grid = grid;
  if (o.footprint) {
    surface::LandingOptions landing;
    landing.footprint_mm = *o.footprint;
    landing.max_slope_deg = o.max_slope;
    landing.max_roughness_mm = o.max_roughness;
    landing.max_step_mm = o.max_step;
    landing.up = Eigen::Vector3d::UnitZ();  // heights grow towards the sensor
    s.landing = landing;
  }
  return s;
}

void PrintSummary(const surface::SurfaceMeasurement& m, size_t images) {
  const surface::PlaneEstimate& plane = m.plane;
  if (plane.status == surface::PlaneStatus::kOk) {
    std::printf("plane at %.3f° to the reference axis, %.3f mm away (range %.3f mm along it), flatness rms %.3f mm, peak %.3f mm\n",
                plane.angle_deg, plane.distance_mm, plane.range_mm, plane.rms_mm, plane.peak_mm);
    std::printf("  %d points on %d stripes of %zu image(s), %d inliers\n", plane.points, plane.stripes, images, plane.inliers);
  } else {
    std::printf("no plane: %s — %s\n", io::ToString(plane.status), plane.reason.c_str());
  }
  if (m.grid) {
    const surface::HeightGrid& g = *m.grid;
    std::printf("height grid: %d×%d nodes of %.3g mm, %s smoothing (%d solve%s), points' σ about it %.4f mm, %d edge nodes\n", g.cols(),
                g.rows(), g.cell, surface::ToString(g.smoothing), g.solves, g.solves == 1 ? "" : "s", g.noise_mm, cv::countNonZero(g.edges));
  }
  if (m.landing) std::printf("landing site: %s — %s\n", io::ToString(m.landing->verdict), m.landing->reason.c_str());
}

// The plane (and landing site) of every image or video frame on its own, on several threads.
void RunStream(const SurfaceCliOptions& o, const Sensor& sensor, const surface::SurfaceOptions& options) {
  if (!o.poses.empty() || !o.ply.empty() || !o.grid_tiff.empty() || !o.grid_png.empty() || !o.grid_mesh.empty() || !o.grid_edges.empty()) {
    throw Error("--poses, --ply and the grid files are for one measurement; leave them out when measuring every frame");
  }
  StreamOptions stream = o.stream;
  stream.inputs = o.images;
  stream.backgrounds = o.backgrounds;
  stream.json = o.json;
  MeasureStream(stream, [&](const StreamFrame& frame) {
    const std::vector<cv::Mat> backgrounds = frame.background.empty() ? std::vector<cv::Mat>{} : std::vector<cv::Mat>{frame.background};
    surface::SurfaceOptions frame_options = options;
    if (frame.bayer != BayerPattern::kNone) frame_options.stripes.bayer = frame.bayer;  // a camera's raw frames
    const surface::SurfaceMeasurement m = surface::MeasureSurface(sensor, {frame.image}, backgrounds, {}, frame_options);
    const surface::PlaneEstimate& plane = m.plane;
    char text[256];
    if (plane.status == surface::PlaneStatus::kOk) {
      std::snprintf(text, sizeof text, "plane at %.3f°, %.3f mm away, flatness rms %.3f mm", plane.angle_deg, plane.distance_mm, plane.rms_mm);
    } else {
      std::snprintf(text, sizeof text, "no plane: %s — %s", io::ToString(plane.status), plane.reason.c_str());
    }
    return StreamResult{io::SurfaceToJson(m, {frame.name}), text, {}, {}};
  });
}

void Run(const SurfaceCliOptions& o) {
  std::vector<std::string> inputs = o.images;
  inputs.insert(inputs.end(), o.backgrounds.begin(), o.backgrounds.end());
  for (const auto& [path, option] : {std::pair{o.ply, "--ply"}, {o.grid_tiff, "--grid"}, {o.grid_png, "--grid-png"}, {o.grid_mesh, "--grid-mesh"},
                                       {o.grid_edges, "--grid-edges"}}) {
    if (!path.empty()) RequireOutputPath(path, inputs, option);
  }
  const Sensor sensor = LoadSensorArgument(o.sensor);
  const surface::SurfaceOptions options = ToOptions(o);
  if (!o.stream.source.empty() || IsStream(o.images, o.each)) {
    RunStream(o, sensor, options);
    return;
  }
  if (o.images.empty()) throw Error("give the image(s) to measure, or a stream with --source");
  RequireNoStreamOptions(o.stream);
  if (!o.backgrounds.empty() && o.backgrounds.size() != o.images.size()) throw Error("give one --background per image");
  const std::vector<Eigen::Isometry3d> poses =
      o.poses.empty() ? std::vector<Eigen::Isometry3d>{} : surface::PosesForImages(surface::ReadPoses(o.poses), o.images);
  std::vector<cv::Mat> images, backgrounds;
  for (const std::string& path : o.images) images.push_back(ReadImage(path));
  for (const std::string& path : o.backgrounds) backgrounds.push_back(ReadImage(path));
  const surface::SurfaceMeasurement m = surface::MeasureSurface(sensor, images, backgrounds, poses, options);
  if (!o.ply.empty()) io::WriteCloudPly(o.ply, m.cloud);
  if (m.grid) {
    if (!o.grid_tiff.empty()) io::WriteGridTiff(o.grid_tiff, *m.grid);
    if (!o.grid_png.empty()) io::WriteGridPng(o.grid_png, *m.grid);
    if (!o.grid_mesh.empty()) io::WriteGridMeshPly(o.grid_mesh, *m.grid);
    if (!o.grid_edges.empty()) io::WriteGridEdges(o.grid_edges, *m.grid);
  }
  if (o.json) {
    PrintJson(io::SurfaceToJson(m, o.images));
  } else {
    PrintSummary(m, o.images.size());
  }
}

}  // namespace

void AddSurfaceCommand(CLI::App& app) {
  auto o = std::make_shared<SurfaceCliOptions>();
  CLI::App* command = app.add_subcommand("surface", "Measure a surface: plane angle and distance, height grid, landing site");
  command->add_option("images", o->images, "image(s), several fused with --poses; or a video");
  command->add_flag("--each", o->each, "measure every image on its own (a video always is): one result per frame");
  AddThreadsOption(command, &o->stream.threads);
  AddSourceOptions(command, &o->stream);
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
  command->add_option("--grid-edges", o->grid_edges, "write the grid's edge mask (8-bit PNG or TIFF, 255 on nodes that straddle a step)");
  command->add_option("--smoothing", o->smoothing, "grid smoothing: robust (keeps steps) or quadratic (thesis eq. 6-9)")->capture_default_str();
  command->add_option("--cell", o->cell, "grid cell, 0.001…1000 mm")->capture_default_str();
  command->add_option("--stiffness", o->stiffness, "grid stiffness τ (thesis eq. 6-9, relative), > 0")->capture_default_str();
  command->add_option("--footprint", o->footprint, "landing-site footprint side, > 0 mm: assess the ground within it");
  command->add_option("--max-slope", o->max_slope, "landing: steepest safe slope, in (0, 90)°")->capture_default_str();
  command->add_option("--max-roughness", o->max_roughness, "landing: roughest safe ground, RMS, > 0 mm")->capture_default_str();
  command->add_option("--max-step", o->max_step, "landing: largest safe step, > 0 mm")->capture_default_str();
  command->add_flag("--no-range-check", o->no_range_check, "measure even outside the sensor's working range");
  command->add_flag("--json", o->json, "print one JSON object");
  command->callback([o] { Run(*o); });
}

}  // namespace monosl::cli
