// monosl.Sensor and monosl.triangulate.
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <cmath>

#include "bindings.h"
#include "convert.h"
#include "monosl/core/image_file.h"
#include "monosl/core/sensor_design.h"
#include "monosl/core/sensor_file.h"
#include "monosl/core/sensor_report.h"
#include "monosl/io/sensor_output.h"
#include "monosl/triangulate/triangulate.h"
#include "option_tables.h"

namespace monosl::python {
namespace {

const std::vector<Field<SensorDesign>>& DesignFields() {
  using O = SensorDesign;
  static const std::vector<Field<O>> fields = {
      MONOSL_FIELD(O, image_width, "px"),
      MONOSL_FIELD(O, image_height, "px"),
      MONOSL_FIELD(O, pixel_pitch_um, "µm"),
      MONOSL_FIELD(O, focal_length_mm, "mm"),
      MONOSL_FIELD(O, line_count, "laser planes"),
      MONOSL_FIELD(O, line_spacing_deg, "angle between adjacent planes; 0 = the widest that keeps all lines in view"),
      MONOSL_FIELD(O, baseline_mm, "camera centre to laser axis; 0 = the largest with unambiguous lines"),
      MONOSL_FIELD(O, working_distance_mm, "nominal, along laser Z"),
      MONOSL_FIELD(O, working_half_range_mm, "half the working range"),
      MONOSL_FIELD(O, fan_angle_deg, "opening of each sheet; 0 = covers the image with margin"),
      {"direction", "'across' or 'down'",
       [](O& o, const py::handle& v) { o.direction = *DirectionFrom(v, false); },
       [](const O& o) { return py::object(py::str(ToString(o.direction))); }},
      MONOSL_FIELD(O, distortion, "lens distortion, OpenCV order k1 k2 p1 p2 [k3 …]; empty = none"),
      {"laser_colour", "'red', 'green', 'blue', 'white' or None (detected per frame)",
       [](O& o, const py::handle& v) { o.laser_colour = LaserColourOrNone(v); },
       [](const O& o) { return o.laser_colour ? py::object(py::str(ToString(*o.laser_colour))) : py::object(py::none()); }},
  };
  return fields;
}

py::array_t<double> PlanesArray(const Sensor& s) {
  std::vector<std::vector<double>> rows;
  for (const Plane& p : s.laser_planes()) rows.push_back({p.normal.x(), p.normal.y(), p.normal.z(), p.offset});
  return Rows(rows, 4);
}

}  // namespace

void BindSensor(py::module_& m) {
  py::class_<Sensor>(m, "Sensor", "Camera + laser fan + the pose between them: everything a measurement needs.")
      .def_static(
          "load", [](const std::string& path) { return LoadSensor(path); }, py::arg("path"),
          "Reads a sensor file (docs/formats.md). Raises monosl.Error naming the problem.")
      .def_static(
          "builtin", [](const std::string& name) { return BuiltinSensor(name); }, py::arg("name"),
          "A built-in sensor: 'thesis' (the five-line gap & flush module) or 'slip' (the single-line gripper sensor).")
      .def_static("builtins", &BuiltinSensorNames, "The names of the built-in sensors.")
      .def_static(
          "design",
          [](const py::kwargs& kwargs) {
            SensorDesign design;
            ApplyOptions(kwargs, DesignFields(), "Sensor.design", &design);
            return DesignSensor(design);
          },
          ("A virtual sensor from a design (as `monosl simulate sensor`); keywords and defaults:\n" + OptionsDoc(DesignFields())).c_str())
      .def(
          "save", [](const Sensor& s, const std::string& path) { SaveSensor(s, path); }, py::arg("path"),
          "Writes the sensor file; raises monosl.Error if it cannot.")
      .def(
          "show", [](const Sensor& s) { return ToPython(io::SensorReportToJson(DescribeSensor(s))); },
          "What the sensor describes, as `monosl sensor show --json`: optics, baseline, triangulation angle, resolutions.")
      .def_property_readonly("width", [](const Sensor& s) { return s.camera().width(); })
      .def_property_readonly("height", [](const Sensor& s) { return s.camera().height(); })
      .def_property_readonly("plane_count", &Sensor::plane_count)
      .def_property_readonly(
          "camera_matrix", [](const Sensor& s) { return Eigen::Matrix3d(s.camera().camera_matrix()); }, "3×3 float64")
      .def_property_readonly("distortion", [](const Sensor& s) { return s.camera().distortion(); })
      .def_property_readonly("laser_planes", &PlanesArray, "N×4 float64: a, b, c, d of a·x + b·y + c·z + d = 0, camera frame (mm)")
      .def_property_readonly("working_range", [](const Sensor& s) -> py::object {
        if (!s.working_range()) return py::none();
        return py::make_tuple(s.working_range()->min_mm, s.working_range()->max_mm);
      })
      .def("__repr__", [](const Sensor& s) {
        return "<monosl.Sensor " + std::to_string(s.camera().width()) + "×" + std::to_string(s.camera().height()) + ", " +
               std::to_string(s.plane_count()) + " laser plane(s)>";
      });

  m.def(
      "read_image", [](const std::string& path) { return ImageArray(ReadImage(path)); }, py::arg("path"),
      "An image file as stored (8 or 16 bit, mono or BGR) → numpy array; raises monosl.Error naming the file.");
  m.def(
      "write_image", [](const std::string& path, const py::handle& image) { WriteImage(path, ImageView(image, "write_image")); },
      py::arg("path"), py::arg("image"), "Writes a numpy image (PNG, TIFF …); raises monosl.Error if it cannot.");
  m.def(
      "triangulate",
      [](const Sensor& sensor, const py::handle& pixels, int plane, const std::string& frame) {
        if (plane < 0 || plane >= sensor.plane_count()) {
          throw Error("triangulate: plane " + std::to_string(plane) + " does not exist; the sensor has planes 0…" +
                      std::to_string(sensor.plane_count() - 1));
        }
        if (frame != "laser" && frame != "camera") throw Error("triangulate: frame must be 'laser' or 'camera', got '" + frame + "'");
        const std::vector<Eigen::Vector2d> list = PixelList(pixels, "triangulate");
        std::vector<TriangulatedPoint> points;
        {
          py::gil_scoped_release release;
          points = Triangulator(sensor).Triangulate(list, plane);
        }
        std::vector<std::vector<double>> rows;
        for (const TriangulatedPoint& p : points) {
          const Eigen::Vector3d& v = frame == "laser" ? p.laser : p.camera;
          rows.push_back(p.ok ? std::vector<double>{v.x(), v.y(), v.z()} : std::vector<double>{NAN, NAN, NAN});
        }
        return Rows(rows, 3);
      },
      py::arg("sensor"), py::arg("pixels"), py::arg("plane"), py::arg("frame") = "laser",
      "Stripe pixels (N×2, x y) on laser plane `plane` → N×3 float64 points (mm) in the laser or camera frame;\n"
      "NaN rows where the ray misses the plane.");
}

}  // namespace monosl::python
