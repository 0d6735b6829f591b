#pragma once
// numpy arrays to and from the images and trajectories of ekfslam.

#include <pybind11/numpy.h>
#include <opencv2/core/mat.hpp>

#include "ekfslam/api/image_view.hpp"
#include "ekfslam/io/trajectory.hpp"

namespace ekfslam::python {

/// A 2-D array as an ImageView into `keep` (a C-contiguous copy when the array is not one):
/// uint8, uint16 and float32 as they are; float64 as float32 when `float_ok`. Throws
/// InputError naming `name` for another dtype or shape.
ImageView image_view(const char* name, const pybind11::array& array, bool float_ok,
                     pybind11::array& keep);

/// A copy of a single-channel cv::Mat as a 2-D array (None for an empty one).
pybind11::object to_array(const cv::Mat& image);

/// [t, x, y, z, qx, qy, qz, qw] of a pose (a TUM trajectory file's row).
pybind11::array_t<double> tum_row(double timestamp, const core::Pose& T);

/// A trajectory as an N×8 array [t, x, y, z, qx, qy, qz, qw] (the TUM file's columns).
pybind11::array_t<double> to_array(const io::Trajectory& trajectory);

/// An N×8 array in the same columns, or the path of a TUM file.
io::Trajectory to_trajectory(const pybind11::object& trajectory);

}  // namespace ekfslam::python
