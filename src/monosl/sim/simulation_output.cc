#include "monosl/sim/simulation_output.h"

#include <Eigen/Geometry>
#include <filesystem>
#include <fstream>

#include "monosl/core/error.h"
#include "monosl/core/image_file.h"
#include "monosl/core/sensor_file.h"

namespace monosl::sim {

using nlohmann::json;

namespace {

json Point(const TruthPoint& p) {
  return {{"pixel", {p.pixel.x(), p.pixel.y()}}, {"laser_mm", {p.laser.x(), p.laser.y(), p.laser.z()}}};
}

json OptionsJson(const RenderOptions& o, uint64_t seed) {
  const CameraOptions& c = o.camera;
  const LaserOptions& l = o.laser;
  return {{"seed", seed},
          {"camera", {{"supersampling", c.supersampling}, {"jitter", c.jitter}, {"blur_sigma_px", c.blur_sigma_px},
                      {"speckle_contrast", c.speckle_contrast}, {"speckle_grain_px", c.speckle_grain_px},
                      {"exposure", c.exposure}, {"gain", c.gain}, {"full_well_electrons", c.full_well_electrons},
                      {"read_noise_electrons", c.read_noise_electrons}, {"bits", c.bits}, {"colour", c.colour}}},
          {"laser", {{"power", l.power}, {"line_power", l.line_power}, {"colour", {l.colour.x(), l.colour.y(), l.colour.z()}},
                     {"sheet_sigma_mm", l.sheet_sigma_mm}, {"divergence_mrad", l.divergence_mrad}}}};
}

}  // namespace

json StripesJson(const std::vector<TruthPiece>& pieces, const Scene& scene, double spacing_px) {
  json out = json::array();
  for (const TruthPiece& piece : pieces) {
    json points = json::array();
    Eigen::Vector2d last = piece.points.front().pixel;
    points.push_back(Point(piece.points.front()));
    for (size_t i = 1; i + 1 < piece.points.size(); ++i) {
      if ((piece.points[i].pixel - last).norm() >= spacing_px) {
        points.push_back(Point(piece.points[i]));
        last = piece.points[i].pixel;
      }
    }
    points.push_back(Point(piece.points.back()));
    std::vector<std::string> surfaces;
    for (const TruthPoint& p : piece.points) {
      const std::string& name = scene.primitives[p.primitive].name;
      if (surfaces.empty() || surfaces.back() != name) surfaces.push_back(name);
    }
    out.push_back({{"plane", piece.plane}, {"surfaces", surfaces}, {"ends", {Point(piece.points.front()), Point(piece.points.back())}},
                   {"points", points}});
  }
  return out;
}

std::vector<RenderedView> RenderSimulation(const Sensor& sensor, const SimulationCase& simulation,
                                           const RenderOptions& options, uint64_t seed,
                                           const std::function<void(int, int)>& progress) {
  std::vector<RenderedView> out;
  const int total = static_cast<int>(simulation.views.size());
  for (int k = 0; k < total; ++k) {
    const SimView& view = simulation.views[k];
    RenderOptions view_options = options;
    view_options.laser.on = options.laser.on && view.laser_on;
    const Renderer renderer(sensor, view.scene, view_options);
    RenderedView rendered;
    rendered.name = view.name;
    rendered.frame = renderer.Render(seed + static_cast<uint64_t>(k), view.laser_off_image);
    if (view_options.laser.on) rendered.stripes = TraceStripes(sensor, view.scene);
    out.push_back(std::move(rendered));
    if (progress) progress(k + 1, total);
  }
  return out;
}

json SimulationTruth(const SimulationCase& simulation, const std::vector<RenderedView>& views, const RenderOptions& options,
                     uint64_t seed) {
  json truth = simulation.truth;
  truth["render"] = OptionsJson(options, seed);
  truth["views"] = json::array();
  for (size_t k = 0; k < views.size(); ++k) {
    const RenderedView& v = views[k];
    json view_truth = simulation.views[k].truth;
    view_truth["name"] = v.name;
    view_truth["image"] = v.name + ".png";
    if (!v.frame.laser_off.empty()) view_truth["laser_off_image"] = v.name + "_off.png";
    view_truth["stripes"] = StripesJson(v.stripes, simulation.views[k].scene);
    truth["views"].push_back(view_truth);
  }
  return truth;
}

std::vector<std::string> WriteSimulation(const std::string& folder, const Sensor& sensor,
                                         const SimulationCase& simulation, const std::vector<RenderedView>& views,
                                         const RenderOptions& options, uint64_t seed) {
  namespace fs = std::filesystem;
  std::error_code error;
  fs::create_directories(folder, error);
  if (error) throw Error(folder + ": cannot create the output folder (" + error.message() + ")");
  std::vector<std::string> written;
  const json truth = SimulationTruth(simulation, views, options, seed);
  for (const RenderedView& v : views) {
    const std::string image = (fs::path(folder) / (v.name + ".png")).string();
    WriteImage(image, v.frame.image);
    written.push_back(image);
    if (!v.frame.laser_off.empty()) {
      const std::string off = (fs::path(folder) / (v.name + "_off.png")).string();
      WriteImage(off, v.frame.laser_off);
      written.push_back(off);
    }
  }
  // A scan's sensor poses, in the CSV that `monosl surface --poses` reads.
  if (!simulation.views.empty() && simulation.views.front().truth.contains("world_from_laser")) {
    const std::string poses_path = (fs::path(folder) / "poses.csv").string();
    std::ofstream poses(poses_path);
    poses.precision(12);
    poses << "image,tx,ty,tz,qw,qx,qy,qz\n";
    for (size_t k = 0; k < views.size(); ++k) {
      const auto& m = simulation.views[k].truth["world_from_laser"];
      Eigen::Matrix3d r;
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) r(i, j) = m[i][j];
      const Eigen::Quaterniond q(r);
      poses << views[k].name << ".png," << m[0][3].get<double>() << "," << m[1][3].get<double>() << "," << m[2][3].get<double>()
            << "," << q.w() << "," << q.x() << "," << q.y() << "," << q.z() << "\n";
    }
    written.push_back(poses_path);
  }
  const std::string truth_path = (fs::path(folder) / "truth.json").string();
  std::ofstream out(truth_path);
  if (!out) throw Error(truth_path + ": cannot write the file");
  out << truth.dump(1) << "\n";
  written.push_back(truth_path);
  const std::string sensor_path = (fs::path(folder) / "sensor.yaml").string();
  SaveSensor(sensor, sensor_path);
  written.push_back(sensor_path);
  return written;
}

}  // namespace monosl::sim
