// The pure models of filter/: motion (F, G), observation (H blocks) and feature
// initialization (both Jacobians, the point covariance), each against numerical Jacobians.

#include <gtest/gtest.h>

#include "ekfslam/filter/feature_initialization.hpp"
#include "ekfslam/filter/motion_model.hpp"
#include "ekfslam/filter/observation_model.hpp"
#include "filter_fixtures.hpp"
#include "support/numerical_jacobian.hpp"

namespace ekfslam::filter {
namespace {

using ekfslam::test::numerical_jacobian;
using test::random_point_in_view;
using test::random_pose;
using test::random_unit_quat;

constexpr int kSamples = 20;

double max_abs_diff(const MatX& a, const MatX& b) {
  return (a - b).cwiseAbs().maxCoeff();
}

core::Pose pose_from(const VecX& v) {
  return pose_from_vector(Vec7(v));
}

TEST(MotionModel, ComposesAsDeadReckoning) {
  core::RandomSource rng(101);
  for (int s = 0; s < kSamples; ++s) {
    const core::Pose T_world_prev = random_pose(rng);
    const core::Pose T_prev_cur = random_pose(rng);
    const core::Pose T_world_cur = propagate_pose(T_world_prev, T_prev_cur);
    const core::Pose expected = core::compose(T_world_prev, T_prev_cur);
    EXPECT_TRUE(T_world_cur.t.isApprox(expected.t, 1e-12));
    EXPECT_LT(core::rotation_angle_between(T_world_cur.q, expected.q), 1e-9);
  }
}

TEST(MotionModel, JacobiansMatchNumerical) {
  core::RandomSource rng(102);
  for (int s = 0; s < kSamples; ++s) {
    core::Pose T_world_prev = random_pose(rng);
    core::Pose T_prev_cur = random_pose(rng);
    if (s % 2 == 1) {  // the models are polynomials: the Jacobians hold off the unit sphere too
      T_world_prev.q *= 1.1;
      T_prev_cur.q *= 0.9;
    }
    Mat7 F;
    Mat7 G;
    propagate_pose(T_world_prev, T_prev_cur, &F, &G);
    const auto f_of_pose = [&](const VecX& v) -> VecX {
      return to_vector(propagate_pose(pose_from(v), T_prev_cur));
    };
    const auto f_of_delta = [&](const VecX& v) -> VecX {
      return to_vector(propagate_pose(T_world_prev, pose_from(v)));
    };
    EXPECT_LT(max_abs_diff(F, numerical_jacobian(f_of_pose, to_vector(T_world_prev))), 1e-8);
    EXPECT_LT(max_abs_diff(G, numerical_jacobian(f_of_delta, to_vector(T_prev_cur))), 1e-8);
  }
}

class ObservationModelTest : public ::testing::TestWithParam<bool> {
 protected:
  camera::PinholeCamera camera_ = test::sr4000_camera(GetParam());
};

INSTANTIATE_TEST_SUITE_P(Distortion, ObservationModelTest, ::testing::Values(true, false),
                         [](const ::testing::TestParamInfo<bool>& info) {
                           return std::string(info.param ? "Distorted" : "Undistorted");
                         });

TEST_P(ObservationModelTest, ProjectsTheCameraFramePoint) {
  core::RandomSource rng(103);
  for (int s = 0; s < kSamples; ++s) {
    const core::Pose T_world_cam = random_pose(rng);
    const Vec3 p_cam = random_point_in_view(rng);
    const std::optional<Vec2> z =
        observe_feature(camera_, T_world_cam, T_world_cam.transform(p_cam));
    ASSERT_TRUE(z.has_value());
    EXPECT_TRUE(z->isApprox(*camera_.project(p_cam), 1e-10));
  }
}

TEST(CameraFramePoint, IsTheInverseTransformAndJacobiansMatchNumerical) {
  core::RandomSource rng(105);
  for (int s = 0; s < kSamples; ++s) {
    const core::Pose T_world_cam = random_pose(rng);
    const Vec3 p_cam = random_point_in_view(rng);
    const Vec3 p_world = T_world_cam.transform(p_cam);
    Mat37 J_pose;
    Mat3 J_feature;
    EXPECT_LT((camera_frame_point(T_world_cam, p_world, &J_pose, &J_feature) - p_cam).norm(),
              1e-12);
    EXPECT_EQ(camera_frame_point(T_world_cam, p_world),
              camera_frame_point(T_world_cam, p_world, &J_pose, nullptr));
    const auto of_pose = [&](const VecX& v) -> VecX {
      return camera_frame_point(pose_from(v), p_world);
    };
    const auto of_feature = [&](const VecX& v) -> VecX {
      return camera_frame_point(T_world_cam, Vec3(v));
    };
    EXPECT_LT(max_abs_diff(J_pose, numerical_jacobian(of_pose, to_vector(T_world_cam))), 1e-8);
    EXPECT_LT(max_abs_diff(J_feature, numerical_jacobian(of_feature, p_world)), 1e-8);
  }
}

TEST_P(ObservationModelTest, JacobiansMatchNumerical) {
  core::RandomSource rng(104);
  for (int s = 0; s < kSamples; ++s) {
    const core::Pose T_world_cam = random_pose(rng);
    const Vec3 p_world = T_world_cam.transform(random_point_in_view(rng));
    Mat27 J_z_pose;
    Mat23 J_z_feature;
    ASSERT_TRUE(observe_feature(camera_, T_world_cam, p_world, &J_z_pose, &J_z_feature));
    const auto h_of_pose = [&](const VecX& v) -> VecX {
      return *observe_feature(camera_, pose_from(v), p_world);
    };
    const auto h_of_feature = [&](const VecX& v) -> VecX {
      return *observe_feature(camera_, T_world_cam, Vec3(v));
    };
    // Entries are O(f / Z) ≈ 40–250 px per unit.
    EXPECT_LT(max_abs_diff(J_z_pose, numerical_jacobian(h_of_pose, to_vector(T_world_cam))), 1e-5);
    EXPECT_LT(max_abs_diff(J_z_feature, numerical_jacobian(h_of_feature, p_world)), 1e-5);
  }
}

TEST_P(ObservationModelTest, PointBehindTheCameraIsNotProjectable) {
  const core::Pose T_world_cam;  // identity
  Mat27 J_z_pose;
  EXPECT_FALSE(observe_feature(camera_, T_world_cam, Vec3(0.1, 0.2, -2.0), &J_z_pose));
  EXPECT_FALSE(observe_feature(camera_, T_world_cam, Vec3(0.1, 0.2, -2.0)));
}

TEST(FeatureInitialization, InvertsTheObservationAndJacobiansMatchNumerical) {
  const camera::PinholeCamera camera = test::sr4000_camera();
  core::RandomSource rng(105);
  for (int s = 0; s < kSamples; ++s) {
    const core::Pose T_world_cam = random_pose(rng);
    const Vec3 p_cam = random_point_in_view(rng);
    Mat37 J_f_pose;
    Mat3 J_f_pcam;
    const Vec3 f = feature_from_camera_point(T_world_cam, p_cam, &J_f_pose, &J_f_pcam);
    EXPECT_TRUE(f.isApprox(T_world_cam.transform(p_cam), 1e-12));
    EXPECT_TRUE(observe_feature(camera, T_world_cam, f)->isApprox(*camera.project(p_cam), 1e-9));
    const auto f_of_pose = [&](const VecX& v) -> VecX {
      return feature_from_camera_point(pose_from(v), p_cam);
    };
    const auto f_of_pcam = [&](const VecX& v) -> VecX {
      return feature_from_camera_point(T_world_cam, Vec3(v));
    };
    EXPECT_LT(max_abs_diff(J_f_pose, numerical_jacobian(f_of_pose, to_vector(T_world_cam))), 1e-8);
    EXPECT_LT(max_abs_diff(J_f_pcam, numerical_jacobian(f_of_pcam, p_cam)), 1e-8);
  }
}

TEST(FeatureInitialization, RangeSigmaIsOneCentimetrePlusHalfAPercent) {
  const camera::PointNoiseConfig config;
  EXPECT_DOUBLE_EQ(camera::range_sigma_m(0.0, config), 0.01);
  EXPECT_DOUBLE_EQ(camera::range_sigma_m(4.0, config), 0.03);
}

TEST(FeatureInitialization, PixelPointCovarianceIsTheBackProjectedNoise) {
  const camera::PinholeCamera camera = test::sr4000_camera();
  camera::PointNoiseConfig config;
  config.pixel_sigma_px = 1.5;
  core::RandomSource rng(106);
  for (const camera::RangeType type : {camera::RangeType::radial, camera::RangeType::z_depth}) {
    for (int s = 0; s < kSamples; ++s) {
      const Vec2 pixel(rng.uniform(5.0, 170.0), rng.uniform(5.0, 138.0));
      const double range = rng.uniform(0.5, 8.0);
      const std::optional<camera::CameraPoint> point =
          camera::camera_point_from_pixel(camera, pixel, range, type, config);
      ASSERT_TRUE(point.has_value());
      EXPECT_TRUE(point->p_cam.isApprox(*camera.back_project(pixel, range, type), 1e-12));
      const double s_r = 0.01 + 0.005 * range;
      const Vec3 variances(2.25, 2.25, s_r * s_r);
      Mat3 J;
      camera.back_project(pixel, range, type, &J);
      const Mat3 expected = J * variances.asDiagonal() * J.transpose();
      EXPECT_LT(max_abs_diff(point->covariance, expected), 1e-14 * expected.norm());
      // The same with a numerical Jacobian (undistortion converges to 1e-9 px, so loosely).
      const auto back = [&](const VecX& uvr) -> VecX {
        return *camera.back_project(Vec2(uvr[0], uvr[1]), uvr[2], type);
      };
      const MatX J_num = numerical_jacobian(back, Vec3(pixel.x(), pixel.y(), range), 1e-4);
      const MatX expected_num = J_num * variances.asDiagonal() * J_num.transpose();
      EXPECT_LT(max_abs_diff(point->covariance, expected_num), 1e-6 * expected.norm());
    }
  }
}

TEST(FeatureInitialization, SensorPointKeepsThePointWithTheSameNoiseModel) {
  const camera::PinholeCamera camera = test::sr4000_camera();
  const camera::PointNoiseConfig config;
  core::RandomSource rng(107);
  for (int s = 0; s < kSamples; ++s) {
    const Vec3 p_cam = random_point_in_view(rng);
    const Vec2 pixel = *camera.project(p_cam);
    const std::optional<camera::CameraPoint> radial =
        camera::camera_point_from_sensor(camera, p_cam, camera::RangeType::radial, config);
    const std::optional<camera::CameraPoint> z_depth =
        camera::camera_point_from_sensor(camera, p_cam, camera::RangeType::z_depth, config);
    ASSERT_TRUE(radial && z_depth);
    EXPECT_EQ(radial->p_cam, p_cam);
    const camera::CameraPoint from_pixel = *camera::camera_point_from_pixel(
        camera, pixel, p_cam.norm(), camera::RangeType::radial, config);
    EXPECT_TRUE(radial->covariance.isApprox(from_pixel.covariance, 1e-6));
    const camera::CameraPoint from_depth = *camera::camera_point_from_pixel(
        camera, pixel, p_cam.z(), camera::RangeType::z_depth, config);
    EXPECT_TRUE(z_depth->covariance.isApprox(from_depth.covariance, 1e-6));
  }
  EXPECT_FALSE(camera::camera_point_from_sensor(camera, Vec3(0.0, 0.0, -1.0),
                                                camera::RangeType::radial, config));
}

}  // namespace
}  // namespace ekfslam::filter
