// The C++ side of the monosl Python package: one submodule per capability.
#include <pybind11/pybind11.h>

#include <opencv2/core.hpp>

#include "bindings.h"
#include "convert.h"
#include "monosl/core/error.h"
#include "monosl/core/version.h"

namespace py = pybind11;

PYBIND11_MODULE(_monosl, m) {
  m.doc() = "monosl: measuring the 3D world with one camera and one multi-line laser";
  m.attr("__version__") = monosl::kVersion;
  // monosl.Error is a ValueError with the CLI's one-line message.
  static py::exception<monosl::Error> error(m, "Error", PyExc_ValueError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const monosl::Error& e) {
      PyErr_SetString(error.ptr(), e.what());
    } catch (const cv::Exception& e) {
      PyErr_SetString(error.ptr(), ("OpenCV: " + e.err).c_str());
    }
  });
  // For the tests: where the image a numpy array is read as lies (its own buffer when no copy is made).
  m.def("_image_view_address", [](const py::handle& array) {
    return reinterpret_cast<uintptr_t>(monosl::python::ImageView(array, "image").data);
  });
  monosl::python::BindSensor(m);
  monosl::python::BindMeasurements(m);
  monosl::python::BindObjects(m);
  monosl::python::BindCalibration(m);
  monosl::python::BindSimulation(m);
}
