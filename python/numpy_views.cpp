#include "numpy_views.hpp"

#include <algorithm>
#include <array>
#include <string>

#include "ekfslam/core/error.hpp"

namespace py = pybind11;

namespace ekfslam::python {
namespace {

template <class T>
ImageView view_as(const py::array& array, PixelFormat format, py::array& keep) {
  auto contiguous = py::array_t<T, py::array::c_style | py::array::forcecast>::ensure(array);
  keep = contiguous;
  return {contiguous.data(), static_cast<int>(contiguous.shape(1)),
          static_cast<int>(contiguous.shape(0)), format,
          static_cast<std::size_t>(contiguous.strides(0))};
}

}  // namespace

ImageView image_view(const char* name, const py::array& array, bool float_ok, py::array& keep) {
  if (array.ndim() != 2) {
    throw InputError(std::string(name) + " image: expected a 2-D array, got " +
                     std::to_string(array.ndim()) + " dimensions");
  }
  if (array.dtype().is(py::dtype::of<std::uint8_t>())) {
    return view_as<std::uint8_t>(array, PixelFormat::u8, keep);
  }
  if (array.dtype().is(py::dtype::of<std::uint16_t>())) {
    return view_as<std::uint16_t>(array, PixelFormat::u16, keep);
  }
  if (array.dtype().is(py::dtype::of<float>()) ||
      (float_ok && array.dtype().is(py::dtype::of<double>()))) {
    return view_as<float>(array, PixelFormat::f32, keep);
  }
  throw InputError(std::string(name) + " image: dtype " +
                   py::str(static_cast<py::object>(array.dtype())).cast<std::string>() +
                   " is not uint8, uint16 or float32");
}

py::object to_array(const cv::Mat& image) {
  if (image.empty()) {
    return py::none();
  }
  const std::vector<py::ssize_t> shape = {image.rows, image.cols};
  const cv::Mat c = image.isContinuous() ? image : image.clone();
  switch (image.depth()) {
    case CV_8U:
      return py::array_t<std::uint8_t>(shape, c.ptr<std::uint8_t>());
    case CV_16U:
      return py::array_t<std::uint16_t>(shape, c.ptr<std::uint16_t>());
    case CV_32F:
      return py::array_t<float>(shape, c.ptr<float>());
    default:
      throw InputError("image of OpenCV depth " + std::to_string(image.depth()) +
                       " has no numpy type here");
  }
}

py::array_t<double> tum_row(double timestamp, const core::Pose& T) {
  return py::array_t<double>(
      8, std::array<double, 8>{timestamp, T.t.x(), T.t.y(), T.t.z(), T.q[1], T.q[2], T.q[3], T.q[0]}
             .data());
}

py::array_t<double> to_array(const io::Trajectory& trajectory) {
  py::array_t<double> out({static_cast<py::ssize_t>(trajectory.size()), py::ssize_t{8}});
  for (std::size_t i = 0; i < trajectory.size(); ++i) {
    const py::array_t<double> row = tum_row(trajectory[i].timestamp, trajectory[i].T_world_cam);
    std::copy_n(row.data(), 8, out.mutable_data(static_cast<py::ssize_t>(i), 0));
  }
  return out;
}

io::Trajectory to_trajectory(const py::object& trajectory) {
  if (py::isinstance<py::str>(trajectory) ||
      py::isinstance(trajectory, py::module_::import("pathlib").attr("Path"))) {
    return io::read_tum_trajectory(py::str(trajectory).cast<std::string>());
  }
  const auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(trajectory);
  if (!a || a.ndim() != 2 || a.shape(1) != 8) {
    throw InputError("a trajectory is an N×8 array [t, x, y, z, qx, qy, qz, qw] or a TUM file");
  }
  const auto v = a.unchecked<2>();
  io::Trajectory out(static_cast<std::size_t>(a.shape(0)));
  for (py::ssize_t i = 0; i < a.shape(0); ++i) {
    io::StampedPose& p = out[static_cast<std::size_t>(i)];
    p.timestamp = v(i, 0);
    p.T_world_cam.t = Vec3(v(i, 1), v(i, 2), v(i, 3));
    p.T_world_cam.q = Quat(v(i, 7), v(i, 4), v(i, 5), v(i, 6)).normalized();
  }
  return out;
}

}  // namespace ekfslam::python
