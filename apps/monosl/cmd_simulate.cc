// monosl simulate — the virtual sensor: renders scenes with their ground truth.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <unistd.h>

#include "cli_util.h"
#include "monosl/core/file_checks.h"
#include "monosl/core/error.h"
#include "monosl/core/sensor_design.h"
#include "monosl/core/sensor_file.h"
#include "monosl/sim/builtin_scenes.h"
#include "monosl/sim/flat_scenes.h"
#include "monosl/sim/scene_file.h"
#include "monosl/sim/simulation_output.h"

namespace monosl::cli {
namespace {

struct SimulateOptions {
  std::string scene;
  std::string sensor = "thesis";
  std::string output;
  uint64_t seed = 1;
  bool list = false;
  bool ideal = false;
  sim::RenderOptions render;
  std::string line_power, laser_colour;
};

struct DesignOptions {
  SensorDesign design;
  std::string direction = "across";
  std::string distortion;
  std::string laser_colour;
  std::string output = "sensor.yaml";
};

void AddRenderOptions(CLI::App* app, SimulateOptions* o) {
  sim::CameraOptions& c = o->render.camera;
  sim::LaserOptions& l = o->render.laser;
  const std::string group = "Camera and laser";
  app->add_option("--supersampling", c.supersampling, "n×n samples per pixel")->capture_default_str()->group(group);
  app->add_flag("--jitter", c.jitter, "jitter the samples within each pixel (seeded)")->group(group);
  app->add_option("--blur", c.blur_sigma_px, "optical blur, Gaussian σ in pixels")->capture_default_str()->group(group);
  app->add_option("--speckle", c.speckle_contrast, "laser speckle contrast 0…1")->capture_default_str()->group(group);
  app->add_option("--speckle-grain", c.speckle_grain_px, "speckle size in pixels")->capture_default_str()->group(group);
  app->add_option("--exposure", c.exposure, "scales all light")->capture_default_str()->group(group);
  app->add_option("--gain", c.gain, "camera gain (amplifies signal and noise)")->capture_default_str()->group(group);
  app->add_option("--full-well", c.full_well_electrons, "electrons at full scale (shot noise); 0 = none")->capture_default_str()->group(group);
  app->add_option("--read-noise", c.read_noise_electrons, "read noise in electrons")->capture_default_str()->group(group);
  app->add_option("--bits", c.bits, "8, 10, 12 or 16 bits per pixel")->capture_default_str()->group(group);
  app->add_flag("--colour", c.colour, "colour (BGR) images instead of mono")->group(group);
  app->add_flag("--ideal", o->ideal, "no noise, blur or speckle; 16-bit images (geometry only)")->group(group);
  app->add_option("--laser-power", l.power, "peak stripe level on white at the nominal distance")->capture_default_str()->group(group);
  app->add_option("--line-power", o->line_power, "per-line power factors, e.g. 1,1,0,1,1")->group(group);
  app->add_option("--laser-colour", o->laser_colour, "laser colour r,g,b (0…1)")->group(group);
  app->add_option("--sheet-sigma", l.sheet_sigma_mm, "laser sheet thickness σ at the nominal distance (mm)")->capture_default_str()->group(group);
}

// "--name value" / "--name=value" pairs left over after the known options.
std::map<std::string, std::string> SceneParameters(const std::vector<std::string>& extras) {
  std::map<std::string, std::string> out;
  for (size_t i = 0; i < extras.size(); ++i) {
    const std::string& a = extras[i];
    if (a.rfind("--", 0) != 0) throw Error("unexpected argument '" + a + "'; scene parameters are given as --name value");
    std::string name = a.substr(2), value;
    const auto eq = name.find('=');
    if (eq != std::string::npos) {
      value = name.substr(eq + 1);
      name = name.substr(0, eq);
    } else {
      if (i + 1 >= extras.size()) throw Error("scene parameter --" + name + " needs a value");
      value = extras[++i];
    }
    std::replace(name.begin(), name.end(), '-', '_');
    out[name] = value;
  }
  return out;
}

void PrintParameters(const std::vector<sim::SceneParameter>& parameters) {
  for (const sim::SceneParameter& p : parameters) {
    std::string flag = p.name;
    std::replace(flag.begin(), flag.end(), '_', '-');
    std::printf("    --%-18s %-22s %s\n", flag.c_str(), p.default_value.c_str(), p.help.c_str());
  }
}

void PrintSceneList() {
  for (const sim::BuiltinScene& scene : sim::BuiltinScenes()) {
    std::cout << scene.name << " — " << scene.summary << "\n";
    PrintParameters(scene.parameters);
  }
  std::cout << "\n2D scenes (no sensor; the camera options do not apply):\n";
  for (const sim::FlatScene& scene : sim::FlatScenes()) {
    std::cout << scene.name << " — " << scene.summary << "\n";
    PrintParameters(scene.parameters);
  }
  std::cout << "\nAny scene can also come from a file: monosl simulate scene.yaml -o DIR (docs/formats.md)\n";
}

void ShowProgress(int done, int total) {
  if (total < 2) return;
  const int width = 30, filled = width * done / total;
  std::fprintf(stderr, "\r  rendering [%s%s] %d/%d", std::string(filled, '#').c_str(), std::string(width - filled, ' ').c_str(),
               done, total);
  if (done == total) std::fprintf(stderr, "\n");
  std::fflush(stderr);
}

void RunSimulate(SimulateOptions& o, const std::vector<std::string>& extras) {
  if (o.list) {
    PrintSceneList();
    return;
  }
  if (o.scene.empty()) throw Error("simulate: name a built-in scene or a scene file (monosl simulate --list shows them)");
  if (o.output.empty()) throw Error("simulate: give the output folder with -o DIR");
  PrepareOutputFolder(o.output, "-o");
  if (sim::IsFlatScene(o.scene)) {
    const std::map<std::string, std::string> parameters = SceneParameters(extras);
    const sim::FlatSimulation simulation = sim::BuildFlatScene(o.scene, parameters, o.seed);
    const auto files = sim::WriteFlatSimulation(o.output, o.scene, parameters, simulation, o.seed);
    std::cout << "wrote " << files.size() << " files to " << o.output << "\n";
    return;
  }
  if (o.ideal) {
    const auto ideal = sim::RenderOptions::Ideal().camera;
    o.render.camera.blur_sigma_px = ideal.blur_sigma_px;
    o.render.camera.full_well_electrons = ideal.full_well_electrons;
    o.render.camera.read_noise_electrons = ideal.read_noise_electrons;
    o.render.camera.speckle_contrast = ideal.speckle_contrast;
    o.render.camera.bits = ideal.bits;
  }
  if (!o.line_power.empty()) {
    o.render.laser.line_power.clear();
    std::stringstream s(o.line_power);
    std::string item;
    while (std::getline(s, item, ',')) o.render.laser.line_power.push_back(ParseNumberList(item, "--line-power", 1)[0]);
  }
  if (!o.laser_colour.empty()) {
    const auto c = ParseNumberList(o.laser_colour, "--laser-colour", 3);
    o.render.laser.colour = Eigen::Vector3d(c[0], c[1], c[2]);
  }
  const Sensor sensor = LoadSensorArgument(o.sensor);
  sim::SimulationCase simulation;
  const std::map<std::string, std::string> parameters = SceneParameters(extras);
  const auto& builtins = sim::BuiltinScenes();
  const bool builtin = std::any_of(builtins.begin(), builtins.end(), [&](const sim::BuiltinScene& s) { return s.name == o.scene; });
  if (!builtin || std::filesystem::is_regular_file(o.scene)) {
    if (!parameters.empty()) throw Error("simulate: scene parameters (--" + parameters.begin()->first + ") apply to built-in scenes only");
    sim::SimView view;
    view.scene = sim::LoadSceneFile(o.scene, &simulation.truth);
    view.laser_off_image = true;
    simulation.views.push_back(view);
    simulation.truth["scene_file"] = o.scene;
  } else {
    simulation = sim::BuildBuiltinScene(o.scene, sensor, parameters);
  }
  const auto views = sim::RenderSimulation(sensor, simulation, o.render, o.seed, isatty(2) ? ShowProgress : nullptr);
  const auto files = sim::WriteSimulation(o.output, sensor, simulation, views, o.render, o.seed);
  std::cout << "wrote " << files.size() << " files to " << o.output << "\n";
}

void RunDesign(DesignOptions& o) {
  o.design.direction = StripeDirectionFromString(o.direction);
  if (!o.distortion.empty()) o.design.distortion = ParseNumberList(o.distortion, "--distortion");
  if (!o.laser_colour.empty()) o.design.laser_colour = LaserColourFromString(o.laser_colour);
  const Sensor sensor = DesignSensor(o.design);
  SaveSensor(sensor, o.output);
  std::cout << "wrote " << o.output << " (monosl sensor show " << o.output << " describes it)\n";
}

}  // namespace

void AddSimulateCommand(CLI::App& app) {
  auto options = std::make_shared<SimulateOptions>();
  CLI::App* command = app.add_subcommand("simulate", "Render scenes as the sensor would see them, with their ground truth");
  command->add_option("scene", options->scene, "a built-in scene (see --list) or a scene file (.yaml, .json)");
  command->add_option("-o,--output", options->output, "output folder: images, truth.json, sensor.yaml");
  command->add_option("--sensor", options->sensor, "sensor.yaml or a built-in sensor")->capture_default_str();
  command->add_option("--seed", options->seed, "random seed 0…2^63: the same seed gives the same bytes")
      ->capture_default_str()
      ->check([](const std::string& text) {
        return !text.empty() && text.find_first_not_of("0123456789") == std::string::npos && text.size() <= 18
                   ? std::string()
                   : "must be a whole number 0…999999999999999999, got '" + text + "'";
      });
  command->add_flag("--list", options->list, "list the built-in scenes and their parameters");
  AddRenderOptions(command, options.get());
  command->allow_extras();
  command->footer("Scene parameters follow as --name value, e.g.: monosl simulate gapflush --gap 4.2 --flush 0.7 --seed 5 -o out/");

  auto design = std::make_shared<DesignOptions>();
  CLI::App* sensor = command->add_subcommand("sensor", "Design a virtual sensor and write its sensor.yaml");
  SensorDesign& d = design->design;
  sensor->add_option("--width", d.image_width, "image width, 16…100000 px")->capture_default_str();
  sensor->add_option("--height", d.image_height, "image height, 16…100000 px")->capture_default_str();
  sensor->add_option("--pitch", d.pixel_pitch_um, "pixel pitch, 0.1…100 µm")->capture_default_str();
  sensor->add_option("--focal", d.focal_length_mm, "lens focal length, 0.5…1000 mm")->capture_default_str();
  sensor->add_option("--lines", d.line_count, "number of laser lines, 1…99")->capture_default_str();
  sensor->add_option("--spacing", d.line_spacing_deg, "angle between lines (deg); 0 = widest that fits")->capture_default_str();
  sensor->add_option("--baseline", d.baseline_mm, "camera–laser baseline (mm); 0 = largest with unambiguous lines")->capture_default_str();
  sensor->add_option("--distance", d.working_distance_mm, "nominal working distance, > 1 mm")->capture_default_str();
  sensor->add_option("--half-range", d.working_half_range_mm, "working range is distance ± this, in (0, distance) mm")->capture_default_str();
  sensor->add_option("--fan", d.fan_angle_deg, "fan angle of each line (deg); 0 = covers the image")->capture_default_str();
  sensor->add_option("--direction", design->direction, "stripes run across or down the image")->capture_default_str();
  sensor->add_option("--distortion", design->distortion, "lens distortion k1,k2,p1,p2[,k3…] (OpenCV order)");
  sensor->add_option("--laser-colour", design->laser_colour, "the laser's colour for colour cameras: red, green, blue or white (default: detected per frame)");
  sensor->add_option("-o,--output", design->output, "sensor file to write")->capture_default_str();
  sensor->callback([design] { RunDesign(*design); });

  command->callback([options, command] {
    if (command->got_subcommand("sensor")) return;
    // The camera and laser options belong to the ray-cast scenes; a 2D scene would ignore them.
    if (sim::IsFlatScene(options->scene)) {
      for (const CLI::Option* option : command->get_options()) {
        if (option->get_group() == "Camera and laser" && option->count() > 0) {
          throw Error("simulate: " + option->get_name() + " is a camera or laser option; the 2D scene " + options->scene +
                      " takes only its own parameters (monosl simulate --list)");
        }
      }
    }
    RunSimulate(*options, command->remaining());
  });
}

}  // namespace monosl::cli
