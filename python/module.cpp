// `import ekfslam`: the estimators for Python (docs/library.md).

#include <pybind11/pybind11.h>

#include "bindings.hpp"
#include "ekfslam/core/error.hpp"
#include "ekfslam/version.hpp"

PYBIND11_MODULE(ekfslam, m) {
  m.doc() = "EKF-SLAM for 3-D cameras: Slam, read_dataset, run_dataset, evaluate";
  m.attr("__version__") = ekfslam::kVersion;
  pybind11::register_exception<ekfslam::InputError>(m, "InputError", PyExc_ValueError);
  pybind11::register_exception<ekfslam::ConfigError>(m, "ConfigError", PyExc_ValueError);
  ekfslam::python::add_slam(m);
  ekfslam::python::add_dataset(m);
  ekfslam::python::add_eval(m);
  ekfslam::python::add_run(m);
}
