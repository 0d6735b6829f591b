#include "ekfslam/api/slam.hpp"

#include <cmath>
#include <limits>
#include <string>

#include "ekfslam/api/frame_from_views.hpp"
#include "ekfslam/api/result_from_step.hpp"
#include "ekfslam/core/error.hpp"
#include "ekfslam/core/stopwatch.hpp"
#include "ekfslam/pipeline/run_sequence.hpp"

namespace ekfslam {

const char* to_string(Method method) {
  switch (method) {
    case Method::vro:
      return "vro";
    case Method::ekf:
      return "ekf";
    case Method::ekf_fr:
      return "ekf-fr";
  }
  return "?";
}

struct Slam::Impl {
  Impl(const SlamConfig& config, const Camera& camera_in)
      : method(config.method), camera(camera_in), model(camera_in.intrinsics) {
    require_config(
        std::isfinite(camera.range_units_per_metre) && camera.range_units_per_metre > 0.0,
        "Camera.range_units_per_metre", "finite and > 0", camera.range_units_per_metre);
    const core::Pose T_world_cam0 = config.T_world_cam0
                                        ? api::from_isometry(*config.T_world_cam0)
                                        : pipeline::mounting_pose(config.config.method.pipeline);
    estimator = pipeline::make_estimator(to_string(method), config.config.method, T_world_cam0,
                                         config.seed);
  }

  Method method;
  Camera camera;
  camera::PinholeCamera model;
  std::unique_ptr<pipeline::Estimator> estimator;
  double last_timestamp = -std::numeric_limits<double>::infinity();
};

Slam::Slam(const SlamConfig& config, const Camera& camera)
    : impl_(std::make_unique<Impl>(config, camera)) {}
Slam::~Slam() = default;
Slam::Slam(Slam&&) noexcept = default;
Slam& Slam::operator=(Slam&&) noexcept = default;

Result Slam::process(double timestamp, const ImageView& intensity, const ImageView& range,
                     const ImageView& confidence) {
  const core::TimePoint start = core::now();
  if (!std::isfinite(timestamp)) {
    throw InputError("timestamp " + std::to_string(timestamp) + " is not finite");
  }
  if (!(timestamp > impl_->last_timestamp)) {
    throw InputError("timestamp " + std::to_string(timestamp) + " s is not after the previous " +
                     std::to_string(impl_->last_timestamp) + " s");
  }
  const io::Frame frame =
      api::frame_from_views(impl_->camera, impl_->model, timestamp, intensity, range, confidence);
  Result result = api::result_from_step(impl_->estimator->process(frame));
  impl_->last_timestamp = timestamp;
  result.process_ms = core::ms_since(start);
  return result;
}

std::vector<MapFeature> Slam::map() const {
  return impl_->estimator->map();
}

Method Slam::method() const {
  return impl_->method;
}

const Camera& Slam::camera() const {
  return impl_->camera;
}

}  // namespace ekfslam
