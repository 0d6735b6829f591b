#pragma once
// The parts of the Python module, each adding its classes and functions to it.

#include <pybind11/pybind11.h>

namespace ekfslam::python {

void add_slam(pybind11::module_& m);     // Camera, Slam, Result, MapFeature
void add_dataset(pybind11::module_& m);  // read_dataset, Dataset, Frame
void add_eval(pybind11::module_& m);     // evaluate
void add_run(pybind11::module_& m);      // run_dataset

}  // namespace ekfslam::python
