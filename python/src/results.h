#pragma once

// Results handed to Python: the Python classes of monosl/_result.py built
// from the CLI's JSON object and the numpy arrays that go with it.
#include <pybind11/pybind11.h>

#include <nlohmann/json.hpp>

#include "convert.h"

namespace monosl::python {

inline py::object MakeResult(const char* kind, const nlohmann::json& data, const py::dict& arrays = py::dict()) {
  return py::module_::import("monosl._result").attr(kind)(ToPython(data), arrays);
}

}  // namespace monosl::python
