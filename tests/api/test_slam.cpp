// ekfslam::Slam runs the estimators as the pipeline builds them: the same poses, the
// covariance in the documented coordinates, the map, a configuration from YAML.

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cstdint>
#include <fstream>
#include <numbers>
#include <set>

#include "ekfslam/core/error.hpp"
#include "ekfslam/core/pose_error.hpp"
#include "ekfslam/pipeline/run_sequence.hpp"
#include "slam_fixtures.hpp"
#include "support/test_data.hpp"

namespace ekfslam {
namespace {

constexpr int kFrames = 6;

TEST(Slam, GivesTheEstimatorsPosesAndCovariances) {
  const std::vector<io::Frame> frames = test::box_room_frames(kFrames);
  for (const Method method : {Method::vro, Method::ekf, Method::ekf_fr}) {
    SlamConfig config;
    config.method = method;
    config.seed = 3;
    Slam slam(config, test::box_room_camera());
    const auto estimator = pipeline::make_estimator(to_string(method), config.config.method,
                                                    core::Pose{}, config.seed);
    for (const io::Frame& frame : frames) {
      const Result r =
          slam.process(frame.timestamp, test::view_of(frame.intensity), test::view_of(frame.range));
      const pipeline::StepResult step = estimator->process(frame);
      EXPECT_EQ(r.timestamp, frame.timestamp);
      EXPECT_EQ(r.T_world_cam.translation(), step.T_world_cam.t) << to_string(method);
      EXPECT_EQ(r.covariance,
                core::minimal_pose_covariance(step.T_world_cam.q, *step.pose_covariance));
      EXPECT_EQ(r.inliers, step.inliers);
      EXPECT_GT(r.process_ms, 0.0);
      EXPECT_FALSE(r.ms_per_stage.empty());
    }
  }
}

TEST(Slam, TracksTheBoxRoom) {
  const std::vector<io::Frame> frames = test::box_room_frames(kFrames);
  Slam slam(SlamConfig{}, test::box_room_camera());
  Result last;
  for (const io::Frame& frame : frames) {
    last =
        slam.process(frame.timestamp, test::view_of(frame.intensity), test::view_of(frame.range));
    EXPECT_FALSE(last.odometry_failed);
  }
  // Truth at the last frame: 0.1 m along x and z, 5 × 1° of yaw.
  EXPECT_LT((last.T_world_cam.translation() - Vec3(0.1, 0.0, 0.1)).norm(), 0.02);
  const Eigen::AngleAxisd rotation(last.T_world_cam.linear());
  EXPECT_NEAR(rotation.angle(), 5 * 0.0175, 0.005);
  EXPECT_GT(last.map_size, 0u);
  EXPECT_EQ(last.consistency.reset, last.consistency.reset_reason != ResetReason::none);
  const Eigen::SelfAdjointEigenSolver<Mat6> eigen(last.covariance);
  EXPECT_GT(eigen.eigenvalues().minCoeff(), 0.0);
}

TEST(Slam, MapHasEveryFeatureWithItsCovariance) {
  const std::vector<io::Frame> frames = test::box_room_frames(3);
  Slam slam(SlamConfig{}, test::box_room_camera());
  Result last;
  for (const io::Frame& frame : frames) {
    last =
        slam.process(frame.timestamp, test::view_of(frame.intensity), test::view_of(frame.range));
  }
  const std::vector<MapFeature> map = slam.map();
  ASSERT_EQ(map.size(), last.map_size);
  std::set<std::uint64_t> ids;
  for (const MapFeature& f : map) {
    ids.insert(f.id);
    // Inside the box room: |x| ≤ 1.5, |y| ≤ 1, z ≤ 3 (a few cm of noise allowed).
    EXPECT_LE(f.p_world_feature.x(), 1.55);
    EXPECT_LE(std::abs(f.p_world_feature.y()), 1.05);
    EXPECT_LE(f.p_world_feature.z(), 3.05);
    EXPECT_LT((f.covariance - f.covariance.transpose()).norm(), 1e-12);
    EXPECT_GT(Eigen::SelfAdjointEigenSolver<Mat3>(f.covariance).eigenvalues().minCoeff(), 0.0);
  }
  EXPECT_EQ(ids.size(), map.size());

  SlamConfig vro;
  vro.method = Method::vro;
  Slam dead_reckoning(vro, test::box_room_camera());
  (void)dead_reckoning.process(0.0, test::view_of(frames[0].intensity),
                               test::view_of(frames[0].range));
  EXPECT_TRUE(dead_reckoning.map().empty());
}

TEST(Slam, StartsAtTheGivenPoseOrTheMountingTilt) {
  const std::vector<io::Frame> frames = test::box_room_frames(1);
  SlamConfig config;
  Eigen::Isometry3d T0 = Eigen::Isometry3d::Identity();
  T0.translation() = Vec3(1.0, 2.0, 3.0);
  config.T_world_cam0 = T0;
  Slam given(config, test::box_room_camera());
  const Result r =
      given.process(0.0, test::view_of(frames[0].intensity), test::view_of(frames[0].range));
  EXPECT_LT((r.T_world_cam.translation() - T0.translation()).norm(), 1e-9);

  SlamConfig tilted;
  tilted.config.method.pipeline.mounting_tilt_deg = -30.0;
  Slam slam(tilted, test::box_room_camera());
  const Result t =
      slam.process(0.0, test::view_of(frames[0].intensity), test::view_of(frames[0].range));
  EXPECT_NEAR(Eigen::AngleAxisd(t.T_world_cam.linear()).angle(), 30.0 * std::numbers::pi / 180.0,
              1e-9);
}

TEST(Slam, ReadsTheCommandLinesYamlConfiguration) {
  test::ScratchDir dir("slam_yaml");
  const std::filesystem::path file = dir.path() / "config.yaml";
  std::ofstream(file) << "pipeline:\n  mounting_tilt_deg: 20\n";
  SlamConfig config;
  config.config = config::load_config(file);
  EXPECT_DOUBLE_EQ(config.config.method.pipeline.mounting_tilt_deg, 20.0);
  Slam slam(config, test::box_room_camera());
  const std::vector<io::Frame> frames = test::box_room_frames(1);
  const Result r =
      slam.process(0.0, test::view_of(frames[0].intensity), test::view_of(frames[0].range));
  EXPECT_NEAR(Eigen::AngleAxisd(r.T_world_cam.linear()).angle(), 20.0 * std::numbers::pi / 180.0,
              1e-9);
}

TEST(Slam, VersionIsTheProjects) {
  EXPECT_STREQ(kVersion, EKFSLAM_PROJECT_VERSION);
  EXPECT_EQ(std::to_string(EKFSLAM_VERSION_MAJOR) + "." + std::to_string(EKFSLAM_VERSION_MINOR) +
                "." + std::to_string(EKFSLAM_VERSION_PATCH),
            EKFSLAM_PROJECT_VERSION);
}

}  // namespace
}  // namespace ekfslam
