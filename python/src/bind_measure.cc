// monosl.stripes, monosl.gapflush, monosl.surface.
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include "bindings.h"
#include "convert.h"
#include "monosl/gapflush/gauge.h"
#include "monosl/io/gapflush_output.h"
#include "monosl/io/stripes_output.h"
#include "monosl/io/surface_output.h"
#include "monosl/stripe/extractor.h"
#include "monosl/surface/surface_measurement.h"
#include "option_tables.h"
#include "results.h"

namespace monosl::python {
namespace {

py::dict StripeArrays(const stripe::StripeResult& r) {
  std::vector<std::vector<double>> centres;
  std::vector<int> pieces, planes;
  for (size_t k = 0; k < r.pieces.size(); ++k) {
    for (const stripe::StripePoint& p : r.pieces[k].points) {
      centres.push_back({p.pixel.x(), p.pixel.y()});
      pieces.push_back(static_cast<int>(k));
      planes.push_back(r.pieces[k].plane);
    }
  }
  py::dict arrays;
  arrays["centres"] = Rows(centres, 2);
  arrays["centre_pieces"] = py::array_t<int>(static_cast<py::ssize_t>(pieces.size()), pieces.data());
  arrays["centre_planes"] = py::array_t<int>(static_cast<py::ssize_t>(planes.size()), planes.data());
  return arrays;
}

py::object Extract(const py::handle& image, const py::handle& background, const Sensor* sensor, const py::kwargs& kwargs) {
  stripe::StripeOptions options;
  ApplyOptions(kwargs, StripeFields(), "stripes.extract", &options);
  const cv::Mat frame = ImageView(image, "stripes.extract image");
  const cv::Mat off = OptionalImageView(background, "stripes.extract background");
  stripe::StripeResult result;
  {
    py::gil_scoped_release release;
    result = stripe::StripeExtractor(options, sensor).Extract(frame, off);
  }
  return MakeResult("StripesResult", io::StripesToJson(result), StripeArrays(result));
}

py::object MeasureGapFlush(const Sensor& sensor, const py::handle& images, const py::handle& backgrounds, const py::kwargs& kwargs) {
  gapflush::GapFlushOptions options;
  ApplyOptions(kwargs, GapFlushFields(), "gapflush.measure", &options);
  const std::vector<cv::Mat> frames = ImageList(images, "gapflush.measure image");
  const std::vector<cv::Mat> offs = backgrounds.is_none() ? std::vector<cv::Mat>{} : ImageList(backgrounds, "gapflush.measure background");
  gapflush::GapFlushResult result;
  {
    py::gil_scoped_release release;
    const gapflush::GapFlushGauge gauge(sensor, options);
    if (frames.size() == 1 && offs.size() <= 1) {
      result = gauge.Measure(frames[0], offs.empty() ? cv::Mat() : offs[0]);
    } else {
      result = gauge.Measure(frames, offs);
    }
  }
  return MakeResult("GapFlushResult", io::GapFlushToJson(result));
}

Eigen::Isometry3d PoseFrom(const py::handle& pose, size_t k) {
  const Eigen::Matrix4d m = pose.cast<Eigen::Matrix4d>();
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  out.linear() = m.topLeftCorner<3, 3>();
  out.translation() = m.topRightCorner<3, 1>();
  if ((out.linear().transpose() * out.linear() - Eigen::Matrix3d::Identity()).norm() > 1e-6) {
    throw Error("surface.measure: pose " + std::to_string(k) + " is not a rigid transform (its 3×3 part is not a rotation)");
  }
  return out;
}

py::dict SurfaceArrays(const surface::SurfaceMeasurement& m) {
  std::vector<std::vector<double>> cloud;
  std::vector<int> planes, frames;
  for (const surface::CloudPoint& p : m.cloud) {
    cloud.push_back({p.position.x(), p.position.y(), p.position.z()});
    planes.push_back(p.plane);
    frames.push_back(p.frame);
  }
  py::dict arrays;
  arrays["cloud"] = Rows(cloud, 3);
  arrays["cloud_planes"] = py::array_t<int>(static_cast<py::ssize_t>(planes.size()), planes.data());
  arrays["cloud_frames"] = py::array_t<int>(static_cast<py::ssize_t>(frames.size()), frames.data());
  if (m.grid) {
    cv::Mat heights;
    m.grid->heights.convertTo(heights, CV_64F);
    py::array_t<double> h({heights.rows, heights.cols});
    std::copy_n(heights.ptr<double>(), heights.total(), h.mutable_data());
    arrays["grid_heights"] = h;
    py::array_t<bool> support({m.grid->support.rows, m.grid->support.cols});
    for (int y = 0; y < m.grid->support.rows; ++y)
      for (int x = 0; x < m.grid->support.cols; ++x) support.mutable_at(y, x) = m.grid->support.at<uint8_t>(y, x) != 0;
    arrays["grid_support"] = support;
    py::array_t<bool> edges({m.grid->edges.rows, m.grid->edges.cols});
    for (int y = 0; y < m.grid->edges.rows; ++y)
      for (int x = 0; x < m.grid->edges.cols; ++x) edges.mutable_at(y, x) = m.grid->edges.at<uint8_t>(y, x) != 0;
    arrays["grid_edges"] = edges;
  }
  return arrays;
}

template <typename Options>
std::optional<Options> OptionalOptions(const py::handle& value, const std::vector<Field<Options>>& fields, const std::string& what) {
  if (value.is_none() || (py::isinstance<py::bool_>(value) && !value.cast<bool>())) return std::nullopt;
  Options o;
  if (py::isinstance<py::dict>(value)) ApplyOptions(value.cast<py::dict>(), fields, what, &o);
  else if (!py::isinstance<py::bool_>(value)) throw Error(what + ": give True or a dict of options");
  return o;
}

py::object MeasureSurface(const Sensor& sensor, const py::handle& images, const py::handle& backgrounds, const py::handle& poses,
                          const Eigen::Vector3d& reference_axis, bool check_working_range, const py::handle& grid,
                          const py::handle& landing, const py::handle& stripes, const std::vector<std::string>& names) {
  surface::SurfaceOptions options;
  options.plane.reference_axis = reference_axis;
  options.check_working_range = check_working_range;
  options.grid = OptionalOptions(grid, GridFields(), "surface.measure grid");
  options.landing = OptionalOptions(landing, LandingFields(), "surface.measure landing");
  if (options.landing && !options.grid) options.grid = surface::HeightGridOptions();
  options.stripes = StripeOptionsFrom(stripes, "surface.measure");
  const std::vector<cv::Mat> frames = ImageList(images, "surface.measure image");
  const std::vector<cv::Mat> offs = backgrounds.is_none() ? std::vector<cv::Mat>{} : ImageList(backgrounds, "surface.measure background");
  std::vector<Eigen::Isometry3d> world_from_laser;
  if (!poses.is_none()) {
    size_t k = 0;
    for (const py::handle& p : poses) world_from_laser.push_back(PoseFrom(p, k++));
  }
  surface::SurfaceMeasurement m;
  {
    py::gil_scoped_release release;
    m = surface::MeasureSurface(sensor, frames, offs, world_from_laser, options);
  }
  return MakeResult("SurfaceResult", io::SurfaceToJson(m, names), SurfaceArrays(m));
}

}  // namespace

void BindMeasurements(py::module_& m) {
  py::module_ stripes = m.def_submodule("stripes", "Laser stripe extraction (thesis 2.3.2, 5.3): sub-pixel centres, ends, laser lines.");
  stripes.def("extract", &Extract, py::arg("image"), py::arg("background") = py::none(), py::arg("sensor") = nullptr,
              ("extract(image, background=None, sensor=None, **options) -> StripesResult\n\n"
               "The laser stripes of a frame (uint8/uint16, H×W, H×W×3/4 BGR, or a Bayer frame with bayer=…),\n"
               "less its laser-off frame. With a sensor, the laser line of each piece. Arrays: centres (N×2 float64,\n"
               "x y), centre_pieces and centre_planes (N int, −1 where the line is not known). Options and defaults:\n" +
               OptionsDoc(StripeFields()))
                  .c_str());

  py::module_ gapflush = m.def_submodule("gapflush", "Gap & flush of car body panels (thesis 5.4).");
  gapflush.def("measure", &MeasureGapFlush, py::arg("sensor"), py::arg("images"), py::arg("backgrounds") = py::none(),
               ("measure(sensor, images, backgrounds=None, **options) -> GapFlushResult\n\n"
                "Gap and flush from one frame or several of one joint (outliers discarded), each with its laser-off\n"
                "frame or none. Options and defaults:\n" +
                OptionsDoc(GapFlushFields()))
                   .c_str());

  py::module_ surface = m.def_submodule("surface", "Plane angle and distance, fused scans, height grid, landing site (thesis 6).");
  surface.def("measure", &MeasureSurface, py::arg("sensor"), py::arg("images"), py::arg("backgrounds") = py::none(),
              py::arg("poses") = py::none(), py::arg("reference_axis") = Eigen::Vector3d(0, 0, 1), py::arg("check_working_range") = true,
              py::arg("grid") = py::none(), py::arg("landing") = py::none(), py::arg("stripes") = py::none(),
              py::arg("names") = std::vector<std::string>{},
              ("measure(sensor, images, backgrounds=None, poses=None, reference_axis=(0, 0, 1), check_working_range=True,\n"
               "        grid=None, landing=None, stripes=None, names=[]) -> SurfaceResult\n\n"
               "The plane of one frame or of several fused by their sensor poses (4×4 world_from_laser each). grid and\n"
               "landing: True or a dict of options (landing implies a grid). names: the frames' names in to_dict().\n"
               "Arrays: cloud (N×3 float64, mm), cloud_planes, cloud_frames (N int), grid_heights (H×W float64, mm),\n"
               "grid_support and grid_edges (H×W bool: nodes with data, nodes that straddle a step) with a grid.\nGrid options:\n" +
               OptionsDoc(GridFields()) + "Landing options:\n" + OptionsDoc(LandingFields()))
                  .c_str());
}

}  // namespace monosl::python
