#include "ekfslam/sim/feature_simulation.hpp"

#include <cmath>
#include <numbers>
#include <optional>

#include "ekfslam/core/error.hpp"
#include "ekfslam/core/quaternion.hpp"
#include "ekfslam/sim/wall_scene.hpp"

namespace ekfslam::sim {
namespace {

bool positive(double x) {
  return std::isfinite(x) && x > 0.0;
}

bool non_negative(double x) {
  return std::isfinite(x) && x >= 0.0;
}

// Wobble frequencies [rad per frame]: slow, and incommensurate so the motion never repeats.
constexpr double kHeightFrequency = 0.17;
constexpr double kPitchFrequency = 0.21;
constexpr double kRollFrequency = 0.13;

}  // namespace

void validate(const FeatureSceneConfig& c) {
  require_config(c.landmarks >= 1, "feature_scene.landmarks", ">= 1",
                 static_cast<double>(c.landmarks));
  require_config(positive(c.circle_radius_m), "feature_scene.circle_radius_m", "> 0",
                 c.circle_radius_m);
  require_config(positive(c.scene_radius_m), "feature_scene.scene_radius_m", "> 0",
                 c.scene_radius_m);
  require_config(std::isfinite(c.scene_top_m) && std::isfinite(c.scene_bottom_m) &&
                     c.scene_top_m < c.scene_bottom_m,
                 "feature_scene.scene_top_m", "finite and < scene_bottom_m", c.scene_top_m);
  require_config(positive(c.step_m), "feature_scene.step_m", "> 0", c.step_m);
  require_config(positive(c.frame_period_s), "feature_scene.frame_period_s", "> 0",
                 c.frame_period_s);
  require_config(non_negative(c.wobble_height_m), "feature_scene.wobble_height_m", ">= 0",
                 c.wobble_height_m);
  require_config(non_negative(c.wobble_pitch_rad), "feature_scene.wobble_pitch_rad", ">= 0",
                 c.wobble_pitch_rad);
  require_config(non_negative(c.wobble_roll_rad), "feature_scene.wobble_roll_rad", ">= 0",
                 c.wobble_roll_rad);
  require_config(positive(c.min_range_m), "feature_scene.min_range_m", "> 0", c.min_range_m);
  require_config(std::isfinite(c.max_range_m) && c.max_range_m > c.min_range_m,
                 "feature_scene.max_range_m", "finite and > min_range_m", c.max_range_m);
  require_config(c.descriptor_dimension >= 2, "feature_scene.descriptor_dimension", ">= 2",
                 static_cast<double>(c.descriptor_dimension));
  require_config(positive(c.descriptor_norm), "feature_scene.descriptor_norm", "> 0",
                 c.descriptor_norm);
  require_config(positive(c.noise.pixel_sigma_px), "point_noise.pixel_sigma_px", "> 0",
                 c.noise.pixel_sigma_px);
  require_config(non_negative(c.noise.range_sigma_base_m), "point_noise.range_sigma_base_m", ">= 0",
                 c.noise.range_sigma_base_m);
  require_config(non_negative(c.noise.range_sigma_ratio), "point_noise.range_sigma_ratio", ">= 0",
                 c.noise.range_sigma_ratio);
}

FeatureScene::FeatureScene(const FeatureSceneConfig& config)
    : config_(config),
      camera_(sr4000_nominal_intrinsics()),
      descriptors_(frontend::DescriptorKind::float_l2, config.descriptor_dimension) {
  validate(config_);
  core::RandomSource rng(config_.scene_seed);
  const Vec3 centre(config_.circle_radius_m, 0.0, 0.0);
  p_world_landmarks_.reserve(config_.landmarks);
  descriptors_.reserve(config_.landmarks);
  std::vector<float> row(config_.descriptor_dimension);
  for (std::size_t j = 0; j < config_.landmarks; ++j) {
    // Uniform over the cylinder: radius ∝ √u over the disk, height uniform.
    const double r = config_.scene_radius_m * std::sqrt(rng.uniform());
    const double phi = rng.uniform(0.0, 2.0 * std::numbers::pi);
    const double y = rng.uniform(config_.scene_top_m, config_.scene_bottom_m);
    p_world_landmarks_.push_back(centre + Vec3(r * std::cos(phi), y, r * std::sin(phi)));

    // A random direction (isotropic Gaussian, normalized): two rows differ by ~√2 · norm.
    Eigen::VectorXd d(config_.descriptor_dimension);
    for (Eigen::Index i = 0; i < d.size(); ++i) {
      d[i] = rng.normal();
    }
    d *= config_.descriptor_norm / d.norm();
    for (std::size_t i = 0; i < row.size(); ++i) {
      row[i] = static_cast<float>(d[static_cast<Eigen::Index>(i)]);
    }
    descriptors_.push_back_floats(row.data());
  }
}

core::Pose FeatureScene::true_pose(std::size_t k) const {
  const double kk = static_cast<double>(k);
  const double R = config_.circle_radius_m;
  const double heading = kk * config_.step_m / R;  // rotation about world Y
  core::Pose T;
  T.t = Vec3(R - R * std::cos(heading), config_.wobble_height_m * std::sin(kHeightFrequency * kk),
             R * std::sin(heading));
  const Quat q_heading = core::quat_from_rotation_vector(Vec3(0.0, heading, 0.0));
  const Quat q_wobble = core::quat_from_rotation_vector(
      Vec3(config_.wobble_pitch_rad * std::sin(kPitchFrequency * kk), 0.0,
           config_.wobble_roll_rad * std::sin(kRollFrequency * kk)));
  T.q = core::quat_multiply(q_heading, q_wobble);
  return T;
}

double FeatureScene::timestamp(std::size_t k) const {
  return static_cast<double>(k) * config_.frame_period_s;
}

std::optional<FeatureScene::LandmarkView> FeatureScene::view(std::size_t j,
                                                             const core::Pose& T_cam_world) const {
  const Vec3 p_cam = T_cam_world.transform(p_world_landmarks_[j]);
  const double range = p_cam.norm();
  if (p_cam.z() <= 0.0 || range < config_.min_range_m || range > config_.max_range_m) {
    return std::nullopt;
  }
  const std::optional<Vec2> pixel = camera_.project(p_cam);
  if (!pixel) {
    return std::nullopt;
  }
  return LandmarkView{range, *pixel};
}

frontend::FrameFeatures FeatureScene::observe(std::size_t k, core::RandomSource& rng) const {
  const core::Pose T_cam_world = core::inverse(true_pose(k));
  frontend::FrameFeatures features;
  features.descriptors = frontend::Descriptors(descriptors_.kind(), descriptors_.dimension());
  const double sigma_px = config_.noise.pixel_sigma_px;
  for (std::size_t j = 0; j < p_world_landmarks_.size(); ++j) {
    const std::optional<LandmarkView> seen = view(j, T_cam_world);
    if (!seen) {
      continue;
    }
    const Vec2 noisy_pixel =
        seen->pixel + Vec2(rng.normal(0.0, sigma_px), rng.normal(0.0, sigma_px));
    if (!camera_.in_image(noisy_pixel)) {
      continue;
    }
    const double noisy_range =
        seen->range + rng.normal(0.0, camera::range_sigma_m(seen->range, config_.noise));
    const std::optional<camera::CameraPoint> point = camera::camera_point_from_pixel(
        camera_, noisy_pixel, noisy_range, camera::RangeType::radial, config_.noise);
    if (!point) {
      continue;
    }
    frontend::Keypoint keypoint;
    keypoint.pixel = noisy_pixel;
    keypoint.p_cam = point->p_cam;
    keypoint.p_cam_covariance = point->covariance;
    keypoint.range = noisy_range;
    features.keypoints.push_back(keypoint);
    features.descriptors.push_back(descriptors_, j);
  }
  features.detected = features.keypoints.size();
  return features;
}

std::vector<std::size_t> FeatureScene::visible_landmarks(std::size_t k) const {
  const core::Pose T_cam_world = core::inverse(true_pose(k));
  std::vector<std::size_t> visible;
  for (std::size_t j = 0; j < p_world_landmarks_.size(); ++j) {
    const std::optional<LandmarkView> seen = view(j, T_cam_world);
    if (seen && camera_.in_image(seen->pixel)) {
      visible.push_back(j);
    }
  }
  return visible;
}

}  // namespace ekfslam::sim
