#pragma once

#include <pybind11/pybind11.h>

namespace monosl::python {

namespace py = pybind11;

void BindSensor(py::module_& m);        // Sensor, triangulate
void BindMeasurements(py::module_& m);  // stripes, gapflush, surface
void BindObjects(py::module_& m);       // slip, circles, track
void BindCalibration(py::module_& m);   // calibrate
void BindSimulation(py::module_& m);    // simulate

}  // namespace monosl::python
