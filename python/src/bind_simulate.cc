// monosl.simulate: the virtual sensor.
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include "bindings.h"
#include "convert.h"
#include "monosl/core/sensor_design.h"
#include "monosl/sim/flat_scenes.h"
#include "monosl/sim/scene_file.h"
#include "monosl/sim/simulation_output.h"
#include "options.h"
#include "results.h"

namespace monosl::python {
namespace {

const std::vector<Field<sim::RenderOptions>>& RenderFields() {
  using O = sim::RenderOptions;
  static const std::vector<Field<O>> fields = {
      MONOSL_NAMED_FIELD(O, "supersampling", camera.supersampling, "n×n samples per pixel"),
      MONOSL_NAMED_FIELD(O, "jitter", camera.jitter, "jitter the samples within each pixel (seeded)"),
      MONOSL_NAMED_FIELD(O, "blur_sigma_px", camera.blur_sigma_px, "optical blur, Gaussian σ in pixels"),
      MONOSL_NAMED_FIELD(O, "speckle_contrast", camera.speckle_contrast, "laser speckle contrast 0…1"),
      MONOSL_NAMED_FIELD(O, "exposure", camera.exposure, "scales all light"),
      MONOSL_NAMED_FIELD(O, "gain", camera.gain, "camera gain (amplifies signal and noise)"),
      MONOSL_NAMED_FIELD(O, "full_well_electrons", camera.full_well_electrons, "electrons at full scale (shot noise); 0 = none"),
      MONOSL_NAMED_FIELD(O, "read_noise_electrons", camera.read_noise_electrons, "read noise in electrons"),
      MONOSL_NAMED_FIELD(O, "bits", camera.bits, "8, 10, 12 or 16 bits per pixel"),
      MONOSL_NAMED_FIELD(O, "colour", camera.colour, "colour (BGR) images instead of mono"),
      MONOSL_NAMED_FIELD(O, "laser_power", laser.power, "peak stripe level on white at the nominal distance"),
      MONOSL_NAMED_FIELD(O, "line_power", laser.line_power, "per-line power factors; empty = all 1"),
      MONOSL_NAMED_FIELD(O, "laser_colour", laser.colour, "laser colour r, g, b (0…1)"),
      MONOSL_NAMED_FIELD(O, "sheet_sigma_mm", laser.sheet_sigma_mm, "laser sheet thickness σ at the nominal distance (mm)"),
  };
  return fields;
}

// Scene parameters as the command line's text values.
std::map<std::string, std::string> ParametersFrom(const py::dict& parameters) {
  std::map<std::string, std::string> out;
  for (const auto& item : parameters) {
    const py::handle v = item.second;
    std::string text;
    if (py::isinstance<py::str>(v)) {
      text = v.cast<std::string>();
    } else if (py::isinstance<py::list>(v) || py::isinstance<py::tuple>(v)) {
      for (const py::handle& x : v) text += (text.empty() ? "" : ",") + std::string(py::str(x));
    } else {
      text = py::str(v);
    }
    out[py::str(item.first)] = text;
  }
  return out;
}

py::object Render(const py::handle& scene, const py::handle& sensor_arg, uint64_t seed, const py::dict& parameters,
                  const py::dict& render) {
  py::list images, laser_off, names;
  if (py::isinstance<py::str>(scene) && sim::IsFlatScene(scene.cast<std::string>())) {
    if (render.size() > 0) throw Error("simulate.render: the 2D scene '" + scene.cast<std::string>() + "' takes no camera options");
    sim::FlatSimulation s;
    const std::map<std::string, std::string> values = ParametersFrom(parameters);
    {
      py::gil_scoped_release release;
      s = sim::BuildFlatScene(scene.cast<std::string>(), values, seed);
    }
    for (size_t k = 0; k < s.images.size(); ++k) {
      images.append(ImageArray(s.images[k]));
      laser_off.append(py::none());
      names.append(s.names[k]);
    }
    py::dict arrays;
    arrays["images"] = images;
    arrays["laser_off"] = laser_off;
    arrays["names"] = names;
    return MakeResult("Simulation", s.truth, arrays);
  }
  const Sensor sensor = sensor_arg.is_none() ? BuiltinSensor("thesis") : sensor_arg.cast<Sensor>();
  sim::RenderOptions options;
  ApplyOptions(render, RenderFields(), "simulate.render", &options);
  sim::SimulationCase simulation;
  if (py::isinstance<py::dict>(scene)) {
    if (parameters.size() > 0) throw Error("simulate.render: scene parameters apply to built-in scenes; put them in the scene dict");
    sim::SimView view;
    view.scene = sim::SceneFromJson(FromPython(scene), "scene");
    view.laser_off_image = true;
    simulation.views.push_back(view);
  } else if (py::isinstance<py::str>(scene)) {
    simulation = sim::BuildBuiltinScene(scene.cast<std::string>(), sensor, ParametersFrom(parameters));
  } else {
    throw Error("simulate.render: scene must be a built-in scene's name or a scene dict (docs/formats.md)");
  }
  std::vector<sim::RenderedView> views;
  {
    py::gil_scoped_release release;
    views = sim::RenderSimulation(sensor, simulation, options, seed);
  }
  for (const sim::RenderedView& v : views) {
    images.append(ImageArray(v.frame.image));
    laser_off.append(v.frame.laser_off.empty() ? py::object(py::none()) : py::object(ImageArray(v.frame.laser_off)));
    names.append(v.name);
  }
  py::dict arrays;
  arrays["images"] = images;
  arrays["laser_off"] = laser_off;
  arrays["names"] = names;
  arrays["sensor"] = py::cast(sensor);
  return MakeResult("Simulation", sim::SimulationTruth(simulation, views, options, seed), arrays);
}

}  // namespace

void BindSimulation(py::module_& m) {
  py::module_ s = m.def_submodule("simulate", "The virtual sensor: ray-cast scenes with their ground truth.");
  s.def("render", &Render, py::arg("scene"), py::arg("sensor") = py::none(), py::arg("seed") = 1,
        py::arg("parameters") = py::dict(), py::arg("render") = py::dict(),
        ("render(scene, sensor=None, seed=1, parameters={}, render={}) -> Simulation\n\n"
         "Renders a built-in scene (by name, with its parameters as in `monosl simulate --list`) or a scene dict\n"
         "(docs/formats.md) as the sensor (default: the thesis sensor) sees it. Returns images and laser_off (lists of\n"
         "numpy arrays, None where a view has no laser-off image), names, sensor, and the truth as to_dict() (truth.json).\n"
         "render: camera and laser options and defaults:\n" +
         OptionsDoc(RenderFields()))
            .c_str());
}

}  // namespace monosl::python
