// ekfslam.Camera, ekfslam.Slam and what Slam.process() returns.

#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <optional>
#include <string>

#include "bindings.hpp"
#include "ekfslam/api/result_from_step.hpp"
#include "ekfslam/core/error.hpp"
#include "ekfslam/ekfslam.hpp"
#include "numpy_views.hpp"

namespace py = pybind11;

namespace ekfslam::python {
namespace {

camera::RangeType parse_range_type(const std::string& name) {
  if (name == "z") {
    return camera::RangeType::z_depth;
  }
  if (name == "radial") {
    return camera::RangeType::radial;
  }
  throw ConfigError("range_type '" + name + "': must be 'z' or 'radial'");
}

Method parse_method(const std::string& name) {
  for (const Method m : {Method::vro, Method::ekf, Method::ekf_fr}) {
    if (name == to_string(m)) {
      return m;
    }
  }
  throw ConfigError("method '" + name + "': must be 'vro', 'ekf' or 'ekf-fr'");
}

Slam make_slam(const std::optional<std::string>& config, const Camera& camera,
               const std::string& method, std::uint64_t seed,
               const std::optional<Mat4>& T_world_cam0) {
  SlamConfig c;
  if (config) {
    c.config = config::load_config(*config);
  }
  c.method = parse_method(method);
  c.seed = seed;
  if (T_world_cam0) {
    c.T_world_cam0 = Eigen::Isometry3d(*T_world_cam0);
  }
  return Slam(c, camera);
}

Result process(Slam& slam, double timestamp, const py::array& intensity, const py::array& range,
               const std::optional<py::array>& confidence) {
  py::array keep_intensity, keep_range, keep_confidence;
  const ImageView i = image_view("intensity", intensity, false, keep_intensity);
  const ImageView r = image_view("range", range, true, keep_range);
  const ImageView c =
      confidence ? image_view("confidence", *confidence, true, keep_confidence) : ImageView{};
  return slam.process(timestamp, i, r, c);
}

}  // namespace

void add_slam(py::module_& m) {
  py::class_<Camera>(m, "Camera", "The camera the frames come from (pixels, metres)")
      .def(py::init([](int width, int height, double fx, double fy, double cx, double cy, double k1,
                       double k2, double p1, double p2, double k3, const std::string& range_type,
                       double range_units_per_metre) {
             return Camera{{width, height, fx, fy, cx, cy, k1, k2, p1, p2, k3},
                           parse_range_type(range_type),
                           range_units_per_metre};
           }),
           py::arg("width"), py::arg("height"), py::arg("fx"), py::arg("fy"), py::arg("cx"),
           py::arg("cy"), py::arg("k1") = 0.0, py::arg("k2") = 0.0, py::arg("p1") = 0.0,
           py::arg("p2") = 0.0, py::arg("k3") = 0.0, py::arg("range_type") = "z",
           py::arg("range_units_per_metre") = 1000.0)
      .def_property_readonly("width", [](const Camera& c) { return c.intrinsics.width; })
      .def_property_readonly("height", [](const Camera& c) { return c.intrinsics.height; })
      .def_property_readonly("fx", [](const Camera& c) { return c.intrinsics.fx; })
      .def_property_readonly("fy", [](const Camera& c) { return c.intrinsics.fy; })
      .def_property_readonly("cx", [](const Camera& c) { return c.intrinsics.cx; })
      .def_property_readonly("cy", [](const Camera& c) { return c.intrinsics.cy; })
      .def_property_readonly("range_type",
                             [](const Camera& c) {
                               return c.range_type == camera::RangeType::radial ? "radial" : "z";
                             })
      .def_readwrite("range_units_per_metre", &Camera::range_units_per_metre);

  py::class_<ConsistencyStatus>(m, "ConsistencyStatus")
      .def_readonly("tested", &ConsistencyStatus::tested)
      .def_readonly("stable_features", &ConsistencyStatus::stable_features)
      .def_readonly("pass_ratio", &ConsistencyStatus::pass_ratio)
      .def_readonly("reset", &ConsistencyStatus::reset)
      .def_property_readonly("reset_reason",
                             [](const ConsistencyStatus& s) { return to_string(s.reset_reason); });

  py::class_<Result>(m, "Result", "One frame's estimate (docs/library.md)")
      .def_readonly("timestamp", &Result::timestamp)
      .def_property_readonly(
          "pose", [](const Result& r) { return Mat4(r.T_world_cam.matrix()); },
          "4x4 camera-to-world transform")
      .def_property_readonly(
          "tum_row",
          [](const Result& r) { return tum_row(r.timestamp, api::from_isometry(r.T_world_cam)); },
          "[t, x, y, z, qx, qy, qz, qw], a row of a TUM trajectory")
      .def_readonly("covariance", &Result::covariance,
                    "6x6 over [dp_world (m), dtheta_camera (rad)]")
      .def_readonly("odometry_failed", &Result::odometry_failed)
      .def_readonly("repeated_frame", &Result::repeated_frame)
      .def_readonly("odometry_status", &Result::odometry_status)
      .def_readonly("keypoints", &Result::keypoints)
      .def_readonly("matches", &Result::matches)
      .def_readonly("inliers", &Result::inliers)
      .def_readonly("map_size", &Result::map_size)
      .def_readonly("consistency", &Result::consistency)
      .def_property_readonly("ms_per_stage",
                             [](const Result& r) {
                               py::dict d;
                               for (const auto& [stage, ms] : r.ms_per_stage) {
                                 d[py::str(stage)] = ms;
                               }
                               return d;
                             })
      .def_readonly("process_ms", &Result::process_ms);

  py::class_<MapFeature>(m, "MapFeature")
      .def_readonly("id", &MapFeature::id)
      .def_readonly("p_world", &MapFeature::p_world_feature)
      .def_readonly("covariance", &MapFeature::covariance);

  py::class_<Slam>(m, "Slam", "vro, ekf or ekf-fr over frames given one by one")
      .def(py::init(&make_slam), py::arg("config"), py::arg("camera"), py::arg("method") = "ekf-fr",
           py::arg("seed") = 0, py::arg("T_world_cam0") = py::none(),
           "config: a YAML file (as `ekfslam run --config`) or None for the defaults")
      .def("process", &process, py::arg("timestamp"), py::arg("intensity"), py::arg("range"),
           py::arg("confidence") = py::none())
      .def("map", &Slam::map)
      .def_property_readonly("method", [](const Slam& s) { return to_string(s.method()); })
      .def_property_readonly("camera", &Slam::camera);
}

}  // namespace ekfslam::python
