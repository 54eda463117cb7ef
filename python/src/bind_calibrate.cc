// monosl.calibrate: camera intrinsics and the laser planes.
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include "bindings.h"
#include "convert.h"
#include "monosl/calib/intrinsics.h"
#include "monosl/calib/laser_calibration.h"
#include "monosl/core/sensor_file.h"
#include "results.h"

namespace monosl::python {
namespace {

using nlohmann::json;

// The target from its keywords: chessboard=(cols, rows) with square_mm, or
// circles=(cols, rows) with pitch_mm (asymmetric for an asymmetric grid).
calib::CalibrationTarget TargetFrom(const py::handle& chessboard, const py::handle& circles, double size_mm, bool asymmetric,
                                    const std::string& what) {
  if (chessboard.is_none() == circles.is_none()) throw Error(what + ": give chessboard=(cols, rows) or circles=(cols, rows)");
  const auto size = (chessboard.is_none() ? circles : chessboard).cast<std::pair<int, int>>();
  if (size.first < 2 || size.second < 2 || size.first > 100 || size.second > 100) {
    throw Error(what + ": a target has 2…100 points a side, got " + std::to_string(size.first) + "×" + std::to_string(size.second));
  }
  if (!(size_mm > 0 && size_mm < 10000)) throw Error(what + ": the square or pitch must be in (0, 10000) mm");
  const calib::BoardSize board{size.first, size.second};
  return chessboard.is_none() ? calib::CalibrationTarget::Circles(board, size_mm, asymmetric)
                              : calib::CalibrationTarget::Chessboard(board, size_mm);
}

std::vector<std::string> NamesFor(const std::vector<std::string>& names, size_t count, const std::string& what) {
  if (names.empty()) {
    std::vector<std::string> out;
    for (size_t k = 0; k < count; ++k) out.push_back("view " + std::to_string(k));
    return out;
  }
  if (names.size() != count) throw Error(what + ": give one name per image");
  return names;
}

json CameraJson(const PinholeCamera& c) {
  const Eigen::Matrix3d& k = c.camera_matrix();
  return {{"image_width", c.width()}, {"image_height", c.height()},
          {"camera_matrix", {{k(0, 0), k(0, 1), k(0, 2)}, {k(1, 0), k(1, 1), k(1, 2)}, {k(2, 0), k(2, 1), k(2, 2)}}},
          {"distortion", c.distortion()}};
}

json IntrinsicsJson(const calib::IntrinsicsResult& r) {
  json out = CameraJson(r.camera);
  out["rms_px"] = r.rms_px;
  out["coverage"] = r.coverage;
  out["reaches_corners"] = r.reaches_corners;
  out["tilt_range_deg"] = r.tilt_range_deg;
  out["k3_fixed"] = r.k3_fixed;
  out["warnings"] = r.warnings;
  out["views"] = json::array();
  for (const calib::ViewReport& v : r.views) {
    out["views"].push_back({{"name", v.name}, {"used", v.used}, {"detector", v.detector}, {"rms_px", v.rms_px}, {"reason", v.reason}});
  }
  return out;
}

// A camera from a camera.yaml path, a Sensor, or an intrinsics result (its to_dict()).
PinholeCamera CameraFrom(const py::handle& camera) {
  if (py::isinstance<py::str>(camera)) return LoadCamera(camera.cast<std::string>());
  if (py::isinstance<Sensor>(camera)) return camera.cast<const Sensor&>().camera();
  const py::object d = py::hasattr(camera, "to_dict") ? camera.attr("to_dict")() : py::reinterpret_borrow<py::object>(camera);
  if (!py::isinstance<py::dict>(d)) throw Error("calibrate.laser: camera must be a camera.yaml path, a Sensor or an intrinsics result");
  const json j = FromPython(d);
  Eigen::Matrix3d k;
  for (int i = 0; i < 3; ++i)
    for (int c = 0; c < 3; ++c) k(i, c) = j.at("camera_matrix").at(i).at(c).get<double>();
  return PinholeCamera(j.at("image_width"), j.at("image_height"), k, j.at("distortion").get<std::vector<double>>());
}

py::object LaserResult(const calib::LaserCalibrationResult& r) {
  json out;
  out["planes"] = json::array();
  for (const calib::PlaneReport& p : r.planes) {
    out["planes"].push_back({{"plane", p.plane}, {"points", p.points}, {"rms_mm", p.rms_mm}, {"rms_px", p.rms_px},
                             {"angle_to_next_deg", p.angle_to_next_deg}});
  }
  out["views"] = json::array();
  for (const calib::TargetView& v : r.views) out["views"].push_back({{"name", v.name}, {"used", v.used}, {"reason", v.reason}});
  out["tilt_spread_deg"] = r.tilt_spread_deg;
  out["warnings"] = r.warnings;
  py::dict arrays;
  arrays["sensor"] = py::cast(r.sensor);
  return MakeResult("LaserCalibrationResult", out, arrays);
}

}  // namespace

void BindCalibration(py::module_& m) {
  py::module_ c = m.def_submodule("calibrate", "Camera intrinsics, and the laser planes (thesis 2.2, 2.3).");
  c.def(
      "intrinsics",
      [](const py::handle& images, const py::handle& chessboard, const py::handle& circles, double square_mm, bool asymmetric,
         const std::vector<std::string>& names, int min_views, double max_view_rms_px) {
        calib::IntrinsicsOptions options;
        options.target = TargetFrom(chessboard, circles, square_mm, asymmetric, "calibrate.intrinsics");
        options.min_views = min_views;
        options.max_view_rms_px = max_view_rms_px;
        options.Check();
        const std::vector<cv::Mat> views = ImageList(images, "calibrate.intrinsics image");
        const std::vector<std::string> labels = NamesFor(names, views.size(), "calibrate.intrinsics");
        calib::IntrinsicsResult r;
        {
          py::gil_scoped_release release;
          r = calib::CalibrateIntrinsics(views, labels, options);
        }
        return MakeResult("IntrinsicsResult", IntrinsicsJson(r));
      },
      py::arg("images"), py::arg("chessboard") = py::none(), py::arg("circles") = py::none(), py::arg("square_mm") = 25.0,
      py::arg("asymmetric") = false, py::arg("names") = std::vector<std::string>{}, py::arg("min_views") = calib::IntrinsicsOptions().min_views,
      py::arg("max_view_rms_px") = calib::IntrinsicsOptions().max_view_rms_px,
      "Camera intrinsics from views of a chessboard (chessboard=(cols, rows) inner corners, square_mm) or a circle grid\n"
      "(circles=(cols, rows), square_mm = the pitch, asymmetric=True for an asymmetric grid) → IntrinsicsResult with\n"
      "camera_matrix, distortion, rms_px and a report per view.");
  c.def(
      "laser",
      [](const py::handle& camera, const py::handle& images, const py::handle& backgrounds, const py::handle& chessboard,
         const py::handle& circles, const py::handle& rectangle, double square_mm, bool asymmetric, int lines,
         const std::vector<std::string>& names) {
        const PinholeCamera cam = CameraFrom(camera);
        calib::LaserCalibrationOptions options;
        options.lines = lines;
        options.Check();
        const std::vector<cv::Mat> on = ImageList(images, "calibrate.laser image");
        const std::vector<cv::Mat> off = backgrounds.is_none() ? std::vector<cv::Mat>{} : ImageList(backgrounds, "calibrate.laser background");
        const std::vector<std::string> labels = NamesFor(names, on.size(), "calibrate.laser");
        calib::LaserCalibrationResult r;
        if (!rectangle.is_none()) {
          if (off.size() != on.size()) throw Error("calibrate.laser: the rectangle method needs one laser-off image per laser-on image");
          const auto size = rectangle.cast<std::pair<double, double>>();
          std::vector<std::pair<cv::Mat, cv::Mat>> pairs;
          for (size_t k = 0; k < on.size(); ++k) pairs.emplace_back(on[k], off[k]);
          py::gil_scoped_release release;
          r = calib::CalibrateLaserWithRectangle(cam, pairs, labels, size.first, size.second, options);
        } else {
          const calib::CalibrationTarget target = TargetFrom(chessboard, circles, square_mm, asymmetric, "calibrate.laser");
          py::gil_scoped_release release;
          r = calib::CalibrateLaserWithTarget(cam, on, off, labels, target, options);
        }
        return LaserResult(r);
      },
      py::arg("camera"), py::arg("images"), py::arg("backgrounds") = py::none(), py::arg("chessboard") = py::none(),
      py::arg("circles") = py::none(), py::arg("rectangle") = py::none(), py::arg("square_mm") = 25.0, py::arg("asymmetric") = false,
      py::arg("lines") = 0, py::arg("names") = std::vector<std::string>{},
      "The laser planes and camera_from_laser → LaserCalibrationResult whose .sensor is the calibrated Sensor.\n"
      "camera: a camera.yaml path, a Sensor, or calibrate.intrinsics' result. The target: rectangle=(width_mm, height_mm)\n"
      "(the thesis's method: laser-on images with their laser-off backgrounds), or chessboard=/circles= as for\n"
      "intrinsics (laser-off images optional). lines: the laser's line count; 0 = the count most views show.");
}

}  // namespace monosl::python
