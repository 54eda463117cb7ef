#include "convert.h"

#include "monosl/core/error.h"

namespace monosl::python {
namespace {

std::string ShapeText(const py::array& a) {
  std::string s = "(";
  for (py::ssize_t i = 0; i < a.ndim(); ++i) s += (i ? ", " : "") + std::to_string(a.shape(i));
  return s + (a.ndim() == 1 ? ",)" : ")");
}

}  // namespace

cv::Mat ImageView(const py::handle& object, const std::string& what) {
  if (!py::isinstance<py::array>(object)) {
    throw Error(what + ": expected a numpy array (uint8 or uint16, H×W or H×W×C), got " +
                std::string(py::str(py::type::of(object).attr("__name__"))));
  }
  const py::array a = py::reinterpret_borrow<py::array>(object);
  int depth;
  if (a.dtype().is(py::dtype::of<uint8_t>())) {
    depth = CV_8U;
  } else if (a.dtype().is(py::dtype::of<uint16_t>())) {
    depth = CV_16U;
  } else {
    throw Error(what + ": images must be uint8 or uint16, got " + std::string(py::str(a.dtype())) +
                "; convert with array.astype(numpy.uint8) or numpy.uint16");
  }
  if (a.ndim() != 2 && a.ndim() != 3) throw Error(what + ": images are H×W or H×W×C arrays, got shape " + ShapeText(a));
  const int channels = a.ndim() == 3 ? static_cast<int>(a.shape(2)) : 1;
  if (channels != 1 && channels != 3 && channels != 4) {
    throw Error(what + ": images have 1, 3 or 4 channels (BGR order), got shape " + ShapeText(a));
  }
  if (a.size() == 0) throw Error(what + ": the image is empty, shape " + ShapeText(a));
  if (!(a.flags() & py::array::c_style)) {
    throw Error(what + ": the array is not C-contiguous (a slice or a transpose); pass numpy.ascontiguousarray(image)");
  }
  // The header points into numpy's buffer: monosl never writes into its inputs.
  return cv::Mat(static_cast<int>(a.shape(0)), static_cast<int>(a.shape(1)), CV_MAKETYPE(depth, channels),
                 const_cast<void*>(a.data()));
}

cv::Mat OptionalImageView(const py::handle& object, const std::string& what) {
  return object.is_none() ? cv::Mat() : ImageView(object, what);
}

std::vector<cv::Mat> ImageList(const py::handle& images, const std::string& what) {
  std::vector<cv::Mat> out;
  if (py::isinstance<py::list>(images) || py::isinstance<py::tuple>(images)) {
    int k = 0;
    for (const py::handle& item : images) out.push_back(ImageView(item, what + " " + std::to_string(k++)));
    if (out.empty()) throw Error(what + ": the list of images is empty");
  } else {
    out.push_back(ImageView(images, what));
  }
  return out;
}

py::array ImageArray(const cv::Mat& image) {
  const py::dtype dtype = image.depth() == CV_16U ? py::dtype::of<uint16_t>() : py::dtype::of<uint8_t>();
  std::vector<py::ssize_t> shape = {image.rows, image.cols};
  if (image.channels() > 1) shape.push_back(image.channels());
  py::array out(dtype, shape);
  const cv::Mat wrap(image.rows, image.cols, image.type(), out.mutable_data());
  image.copyTo(wrap);
  return out;
}

std::vector<Eigen::Vector2d> PixelList(const py::handle& object, const std::string& what) {
  const py::array_t<double, py::array::c_style | py::array::forcecast> a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(object);
  if (!a || a.ndim() != 2 || a.shape(1) != 2) throw Error(what + ": expected an N×2 array of pixels (x, y)");
  std::vector<Eigen::Vector2d> out;
  for (py::ssize_t i = 0; i < a.shape(0); ++i) out.emplace_back(a.at(i, 0), a.at(i, 1));
  return out;
}

py::array_t<double> Rows(const std::vector<std::vector<double>>& rows, int columns) {
  py::array_t<double> out({static_cast<py::ssize_t>(rows.size()), static_cast<py::ssize_t>(columns)});
  auto view = out.mutable_unchecked<2>();
  for (size_t i = 0; i < rows.size(); ++i)
    for (int j = 0; j < columns; ++j) view(i, j) = rows[i][j];
  return out;
}

py::object ToPython(const nlohmann::json& v) {
  switch (v.type()) {
    case nlohmann::json::value_t::null: return py::none();
    case nlohmann::json::value_t::boolean: return py::bool_(v.get<bool>());
    case nlohmann::json::value_t::number_integer: return py::int_(v.get<int64_t>());
    case nlohmann::json::value_t::number_unsigned: return py::int_(v.get<uint64_t>());
    case nlohmann::json::value_t::number_float: return py::float_(v.get<double>());
    case nlohmann::json::value_t::string: return py::str(v.get<std::string>());
    case nlohmann::json::value_t::array: {
      py::list out;
      for (const nlohmann::json& item : v) out.append(ToPython(item));
      return out;
    }
    case nlohmann::json::value_t::object: {
      py::dict out;
      for (auto it = v.begin(); it != v.end(); ++it) out[py::str(it.key())] = ToPython(it.value());
      return out;
    }
    default: return py::none();
  }
}

nlohmann::json FromPython(const py::handle& v) {
  if (v.is_none()) return nullptr;
  if (py::isinstance<py::bool_>(v)) return v.cast<bool>();
  if (py::isinstance<py::int_>(v)) return v.cast<int64_t>();
  if (py::isinstance<py::float_>(v)) return v.cast<double>();
  if (py::isinstance<py::str>(v)) return v.cast<std::string>();
  if (py::isinstance<py::dict>(v)) {
    nlohmann::json out = nlohmann::json::object();
    for (const auto& item : v.cast<py::dict>()) out[py::str(item.first).cast<std::string>()] = FromPython(item.second);
    return out;
  }
  if (py::isinstance<py::list>(v) || py::isinstance<py::tuple>(v)) {
    nlohmann::json out = nlohmann::json::array();
    for (const py::handle& item : v) out.push_back(FromPython(item));
    return out;
  }
  throw Error("expected numbers, text, lists or dicts, got " + std::string(py::str(py::type::of(v).attr("__name__"))));
}

}  // namespace monosl::python
