// ekfslam.read_dataset(): a recorded or simulated dataset's frames as numpy arrays.

#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <memory>
#include <optional>
#include <string>

#include "bindings.hpp"
#include "ekfslam/core/error.hpp"
#include "ekfslam/ekfslam.hpp"
#include "ekfslam/io/dataset.hpp"
#include "ekfslam/pipeline/run_sequence.hpp"
#include "numpy_views.hpp"

namespace py = pybind11;

namespace ekfslam::python {
namespace {

using DatasetPtr = std::shared_ptr<io::Dataset>;

// Iterates a dataset's frames in order.
struct FrameIterator {
  DatasetPtr dataset;
  std::size_t next = 0;
};

DatasetPtr read_dataset(const std::string& path, const std::optional<std::string>& format,
                        std::optional<double> depth_scale) {
  io::DatasetOptions options;
  if (format) {
    options.format = io::parse_dataset_format(*format);
    if (!options.format) {
      throw ConfigError("format '" + *format + "': not a dataset format");
    }
  }
  options.depth_scale = depth_scale;
  return io::open_dataset(path, options);
}

}  // namespace

void add_dataset(py::module_& m) {
  py::class_<io::Frame>(m, "Frame", "One frame: intensity, range [m], confidence")
      .def_readonly("timestamp", &io::Frame::timestamp)
      .def_property_readonly("intensity", [](const io::Frame& f) { return to_array(f.intensity); })
      .def_property_readonly("range", [](const io::Frame& f) { return to_array(f.range); })
      .def_property_readonly("confidence",
                             [](const io::Frame& f) { return to_array(f.confidence); });

  py::class_<FrameIterator>(m, "FrameIterator")
      .def("__iter__", [](FrameIterator& it) -> FrameIterator& { return it; })
      .def("__next__", [](FrameIterator& it) {
        if (it.next >= it.dataset->size()) {
          throw py::stop_iteration();
        }
        return it.dataset->frame(it.next++);
      });

  py::class_<io::Dataset, DatasetPtr>(m, "Dataset")
      .def("__len__", &io::Dataset::size)
      .def("__getitem__", &io::Dataset::frame, py::arg("index"))
      .def("__iter__", [](const DatasetPtr& d) { return FrameIterator{d}; })
      .def("timestamp", &io::Dataset::timestamp, py::arg("index"))
      .def(
          "initial_pose",
          [](const io::Dataset& d, std::size_t index) {
            return core::to_matrix(pipeline::initial_pose(d, index, {}));
          },
          py::arg("index") = 0,
          "4x4 pose of frame `index` as `ekfslam run` starts: the ground truth's, else identity")
      .def_property_readonly("format",
                             [](const io::Dataset& d) { return io::to_string(d.format()); })
      .def_property_readonly("camera",
                             [](const io::Dataset& d) {
                               return Camera{d.camera().intrinsics(), d.range_type()};
                             })
      .def_property_readonly("ground_truth", [](const io::Dataset& d) -> py::object {
        if (!d.ground_truth()) {
          return py::none();
        }
        return to_array(*d.ground_truth());
      });

  m.def("read_dataset", &read_dataset, py::arg("path"), py::arg("format") = py::none(),
        py::arg("depth_scale") = py::none(),
        "Opens a dataset folder (tum, tof-folder, sr4000; detected unless `format` is given)");
}

}  // namespace ekfslam::python
