#pragma once

// Conversions between numpy and the C++ types of monosl, shared by the bindings.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "monosl/core/error.h"

namespace monosl::python {

namespace py = pybind11;

// A cv::Mat header on a numpy image's own memory (no copy): uint8 or
// uint16, H×W or H×W×C (C = 1, 3 or 4, OpenCV's BGR order), C-contiguous.
// Throws monosl::Error naming `what` and the problem for any other array.
cv::Mat ImageView(const py::handle& array, const std::string& what);
// None → an empty image.
cv::Mat OptionalImageView(const py::handle& array, const std::string& what);
// One image, or a list or tuple of them.
std::vector<cv::Mat> ImageList(const py::handle& images, const std::string& what);

// A copy of an image as a numpy array (H×W or H×W×C).
py::array ImageArray(const cv::Mat& image);

// N×2 float64 array → pixels; throws monosl::Error for another shape.
std::vector<Eigen::Vector2d> PixelList(const py::handle& array, const std::string& what);
// Rows of doubles as an N×K float64 array.
py::array_t<double> Rows(const std::vector<std::vector<double>>& rows, int columns);

// A JSON value as Python objects (dict, list, float, int, str, bool, None), and back.
py::object ToPython(const nlohmann::json& value);
nlohmann::json FromPython(const py::handle& value);

}  // namespace monosl::python
