// Every method by name, and the OpenCV baselines behind the Estimator interface: the same
// frame convention, first pose and failure flags as our methods.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "ekfslam/core/error.hpp"
#include "ekfslam/core/quaternion.hpp"
#include "ekfslam/eval/trajectory_metrics.hpp"
#include "ekfslam/methods/methods.hpp"
#include "ekfslam/pipeline/run_sequence.hpp"
#include "ekfslam/pipeline/run_writer.hpp"
#include "support/box_room.hpp"
#include "support/test_data.hpp"

namespace ekfslam::methods {
namespace {

using pipeline::FrameRange;
using pipeline::initial_pose;
using pipeline::MethodConfig;
using pipeline::PipelineConfig;
using pipeline::RunSummary;
using pipeline::RunWriter;
using pipeline::StepResult;

// Frames k = 0..3 of the box room along a path that starts at a pose far from identity
// (turned 20° right, shifted) and moves 3 cm per frame along the camera's own x and z.
std::vector<core::Pose> box_room_path() {
  core::Pose T;
  T.t = Vec3(0.2, -0.1, -0.3);
  T.q = core::quat_from_rotation_vector(Vec3(0.0, 20.0 * std::numbers::pi / 180.0, 0.0));
  std::vector<core::Pose> path;
  for (int k = 0; k < 4; ++k) {
    core::Pose step;
    step.t = Vec3(0.03 * k, 0.0, 0.02 * k);
    path.push_back(core::compose(T, step));
  }
  return path;
}

TEST(EveryMethod, StartsAtTheFirstPoseAndMovesInTheWorldFrame) {
  const camera::PinholeCamera camera(test::box_room_intrinsics());
  const std::vector<core::Pose> path = box_room_path();
  for (const std::string& method : method_names()) {
    const auto estimator = methods::make_estimator(method, MethodConfig{}, path[0], 0);
    EXPECT_EQ(estimator->name(), method);
    StepResult step;
    for (std::size_t k = 0; k < path.size(); ++k) {
      io::Frame frame = test::render_box_room(camera, path[k]);
      frame.timestamp = 0.1 * static_cast<double>(k);
      step = estimator->process(frame);
      EXPECT_FALSE(step.vro_failed) << method << " frame " << k << ": " << step.vro_status;
      if (k == 0) {
        EXPECT_EQ(step.T_world_cam.t, path[0].t) << method;
        EXPECT_EQ(step.vro_status, "first_frame") << method;
      }
    }
    // 9 cm along the camera's x and 6 cm along its z, turned 20° about the world's y.
    const double error = (step.T_world_cam.t - path.back().t).norm();
    std::cout << "[ info     ] " << method << ": end position error " << error << " m\n";
    // Measured: 1.1 cm for cv-rgbd (photometric only, see test_rgbd_odometry.cpp), under
    // 2 mm for the others.
    EXPECT_LT(error, method == "cv-rgbd" ? 0.015 : 0.005)
        << method << ": " << step.T_world_cam.t.transpose() << " vs " << path.back().t.transpose();
    EXPECT_LT(core::rotation_angle_between(step.T_world_cam.q, path.back().q),
              0.5 * std::numbers::pi / 180.0)
        << method;
  }
}

TEST(Baselines, AreDeterministicAndIgnoreTheSeed) {
  for (const std::string& method : method_names()) {
    EXPECT_EQ(method_uses_seed(method), method.rfind("cv-", 0) != 0) << method;
  }
  EXPECT_THROW((void)method_uses_seed("slam9000"), ConfigError);
  const camera::PinholeCamera camera(test::box_room_intrinsics());
  const std::vector<core::Pose> path = box_room_path();
  const auto a = methods::make_estimator("cv-icp", MethodConfig{}, path[0], 1);
  const auto b = methods::make_estimator("cv-icp", MethodConfig{}, path[0], 2);
  for (const core::Pose& T : path) {
    const io::Frame frame = test::render_box_room(camera, T);
    EXPECT_EQ(a->process(frame).T_world_cam.t, b->process(frame).T_world_cam.t);
  }
}

TEST(Baselines, AFailedStepKeepsThePoseAndIsFlagged) {
  const camera::PinholeCamera camera(test::box_room_intrinsics());
  const std::vector<core::Pose> path = box_room_path();
  const auto estimator = methods::make_estimator("cv-rgbd-icp", MethodConfig{}, path[0], 0);
  const StepResult first = estimator->process(test::render_box_room(camera, path[0]));
  io::Frame blank = test::render_box_room(camera, path[1]);
  blank.range.setTo(cv::Scalar(0.0f));
  const StepResult failed = estimator->process(blank);
  EXPECT_TRUE(failed.vro_failed);
  EXPECT_EQ(failed.vro_status, "baseline_failed");
  EXPECT_EQ(failed.T_world_cam.t, first.T_world_cam.t);
  EXPECT_EQ(failed.T_world_cam.q, first.T_world_cam.q);
  ASSERT_EQ(failed.ms_per_stage.size(), 2u);
  EXPECT_EQ(failed.ms_per_stage[0].first, "convert");
  EXPECT_EQ(failed.ms_per_stage[1].first, "odometry");
}

// 30 frames of the recorded 7-Scenes stretch through every method, against its ground truth.
TEST(EveryMethod, Tracks30FramesOf7Scenes) {
  EKFSLAM_REQUIRE_SHARED_DATA(root, "7scenes_1000");
  const auto dataset = io::open_dataset(root);
  const FrameRange range{0, 30};
  for (const std::string& method : method_names()) {
    test::ScratchDir out("seven_scenes_" + method);
    const auto estimator = methods::make_estimator(method, MethodConfig{},
                                                   initial_pose(*dataset, 0, PipelineConfig{}), 0);
    RunWriter writer(out.path());
    const RunSummary summary = run_sequence(*dataset, *estimator, range, writer);
    EXPECT_EQ(summary.steps, 30u) << method;
    EXPECT_EQ(summary.vro_failures, 0u) << method;
    const eval::TrajectoryMetrics m =
        eval::evaluate_trajectory(*dataset->ground_truth(), writer.trajectory());
    std::cout << "[ info     ] " << method << ": ATE " << m.ate_rmse_m << " m, RPE "
              << m.rpe_trans_rmse_m_per_s << " m/s over " << m.path_length_m << " m\n";
    // Measured (seed 0): ATE 2.0–7.2 mm over the 0.067 m these frames travel; RPE up to
    // 0.05 m/s (cv-icp). About twice that is the bound.
    EXPECT_LT(m.ate_rmse_m, 0.015) << method;
    EXPECT_LT(m.rpe_trans_rmse_m_per_s, 0.1) << method;
  }
}

}  // namespace
}  // namespace ekfslam::methods
