// ekf-fr-lc (loop/loop_closing_estimator.hpp) on the simulated wall: keyframes along the
// online trajectory, one node each, every odometry edge's covariance usable (across the
// resets too), SIFT descriptors kept exactly, and without an accepted loop the method is
// ekf-fr exactly.

#include "ekfslam/loop/loop_closing_estimator.hpp"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>

#include <deque>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "ekfslam/core/error.hpp"
#include "ekfslam/frontend/feature_extractor.hpp"
#include "ekfslam/loop/loop_outputs.hpp"
#include "ekfslam/sim/wall_scene.hpp"
#include "support/wall_dataset.hpp"

namespace ekfslam::loop {
namespace {

TEST(LoopClosingEstimator, KeyframesAcrossResetsAndWithoutLoopsItIsEkfFr) {
  const io::Trajectory truth = sim::wall_trajectory(20);
  const std::vector<io::Frame> frames = test::render_wall_frames(truth);
  // A pixel σ ten times the real one: ekf-fr resets (test_ekf_slam.cpp).
  pipeline::EkfSlamConfig ekf;
  ekf.update.pixel_sigma_px = 10.0;
  ekf.keypoint_noise.enabled = false;  // not measured: kept at 10 px
  pipeline::EkfSlamEstimator ekf_fr({}, ekf, truth.front().T_world_cam, 3, /*with_reset=*/true);
  LoopClosureConfig config;
  config.keyframes.translation_m = 0.02;  // the wall's steps are short: a keyframe every few
  LoopClosingEstimator lc({}, ekf, config, truth.front().T_world_cam, 3);
  // The same run with its candidates streamed to loops.jsonl as they come.
  const std::filesystem::path streamed_dir =
      std::filesystem::temp_directory_path() / "ekfslam_test_loop_streamed";
  std::filesystem::remove_all(streamed_dir);
  std::filesystem::create_directories(streamed_dir);
  LoopClosingEstimator streamed({}, ekf, config, truth.front().T_world_cam, 3);
  stream_loop_candidates(streamed_dir, streamed);
  EXPECT_TRUE(streamed.has_candidate_sink());
  EXPECT_FALSE(lc.has_candidate_sink());
  std::size_t resets = 0;
  std::vector<pipeline::StepResult> fr_steps, lc_steps;
  for (const io::Frame& frame : frames) {
    fr_steps.push_back(ekf_fr.process(frame));
    lc_steps.push_back(lc.process(frame));
    static_cast<void>(streamed.process(frame));
    resets += lc_steps.back().filter->reset ? 1 : 0;
  }
  ASSERT_GT(resets, 0u);
  EXPECT_EQ(lc.ended_processes(), resets);
  const LoopClosure& loop = lc.loop_closure();
  const std::deque<Keyframe>& keyframes = loop.kept_keyframes();  // no loop here: every one
  ASSERT_EQ(keyframes.size(), loop.keyframe_count());
  ASSERT_GT(keyframes.size(), 2u);
  EXPECT_LT(keyframes.size(), frames.size());
  EXPECT_EQ(loop.graph().node_count(), keyframes.size());
  EXPECT_EQ(keyframes.front().step, 0u);
  std::size_t bytes = 0;
  bool crosses_a_reset = false;
  for (std::size_t i = 0; i < keyframes.size(); ++i) {
    const Keyframe& kf = keyframes[i];
    EXPECT_EQ(kf.id, i);
    EXPECT_EQ(kf.p_cam.size(), kf.descriptors.size());
    EXPECT_LE(kf.p_cam.size(), config.keyframes.max_keypoints);
    EXPECT_GE(kf.p_cam.size(), config.min_matches);
    // Its online pose is the filter's pose of its step.
    EXPECT_LT((kf.T_world_cam.t - fr_steps[kf.step].T_world_cam.t).norm(), 1e-12);
    if (i > 0) {
      EXPECT_GT(kf.step, keyframes[i - 1].step);
      EXPECT_GE(kf.process, keyframes[i - 1].process);
      crosses_a_reset = crosses_a_reset || kf.process > keyframes[i - 1].process;
    }
    bytes += kf.memory_bytes();
  }
  EXPECT_TRUE(crosses_a_reset);
  EXPECT_EQ(loop.keyframe_bytes(), bytes);
  // Every odometry edge: consecutive keyframes, the online relative pose, a usable information.
  ASSERT_EQ(loop.graph().edges().size(), keyframes.size() - 1 + loop.accepted_loops());
  for (const PoseGraphEdge& e : loop.graph().edges()) {
    EXPECT_TRUE(e.information.allFinite());
    EXPECT_EQ(Eigen::LLT<Mat6>(e.information).info(), Eigen::Success);
    if (e.kind == EdgeKind::odometry) {
      EXPECT_EQ(e.to, e.from + 1);
      const core::Pose T =
          core::compose(core::inverse(keyframes[e.from].T_world_cam), keyframes[e.to].T_world_cam);
      EXPECT_LT((e.T_from_to.t - T.t).norm(), 1e-12);
    }
  }
  const io::Trajectory optimized = lc.optimized_trajectory();
  ASSERT_EQ(optimized.size(), frames.size());
  EXPECT_EQ(lc.filter_trajectory().size(), frames.size());
  // The run files, and the summary keys `ekfslam run` prints (apps/ekfslam/run_command.cpp).
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / "ekfslam_test_loop_outputs";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const nlohmann::json summary = write_loop_outputs(dir, lc);
  for (const char* key : {"keyframes", "keyframe_bytes", "bytes_per_keyframe", "processes", "nodes",
                          "reachable_pairs", "candidates", "accepted_loops", "optimizations",
                          "released_keyframes", "merged_keyframes", "edges"}) {
    ASSERT_TRUE(summary.contains(key) && summary[key].is_number_unsigned()) << key;
  }
  EXPECT_TRUE(summary["loop_ms"].is_number());
  EXPECT_EQ(summary["processes"].get<std::size_t>(), resets + 1);
  EXPECT_EQ(summary["keyframes"].get<std::size_t>(), keyframes.size());
  for (const char* file : {"trajectory_optimized.txt", "loops.jsonl", "graph.g2o"}) {
    EXPECT_TRUE(std::filesystem::exists(dir / file)) << file;
  }
  // Streamed, the candidates are not kept, and the file is the one written at the end.
  ASSERT_GT(lc.candidates().size(), 0u);
  EXPECT_EQ(lc.candidate_count(), lc.candidates().size());
  EXPECT_EQ(streamed.candidate_count(), lc.candidate_count());
  EXPECT_TRUE(streamed.candidates().empty());
  const nlohmann::json streamed_summary = write_loop_outputs(streamed_dir, streamed);
  EXPECT_EQ(streamed_summary["candidates"], summary["candidates"]);
  const auto read = [](const std::filesystem::path& path) {
    std::ifstream in(path);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  EXPECT_EQ(read(streamed_dir / "loops.jsonl"), read(dir / "loops.jsonl"));
  EXPECT_FALSE(read(dir / "loops.jsonl").empty());
  std::filesystem::remove_all(streamed_dir);
  std::filesystem::remove_all(dir);
  EXPECT_THROW(stream_loop_candidates(dir / "missing" / "folder", streamed), InputError);
  if (loop.accepted_loops() == 0) {
    for (std::size_t k = 0; k < frames.size(); ++k) {
      EXPECT_LT((lc_steps[k].T_world_cam.t - fr_steps[k].T_world_cam.t).norm(), 1e-12) << k;
      EXPECT_LT((optimized[k].T_world_cam.t - fr_steps[k].T_world_cam.t).norm(), 1e-9) << k;
    }
  }
}

TEST(LoopClosingEstimator, SiftDescriptorsOfAKeyframeRoundTripExactly) {
  const io::Trajectory truth = sim::wall_trajectory(2);
  const std::vector<io::Frame> frames = test::render_wall_frames(truth);
  frontend::FeatureExtractor extractor(frontend::FeatureConfig{});  // SIFT
  const frontend::FrameFeatures features = extractor.extract(frames.front());
  ASSERT_GT(features.keypoints.size(), 20u);
  KeyframeConfig config;
  config.max_keypoints = features.keypoints.size();  // all of them, in order
  const Keyframe kf = make_keyframe(features, {}, config);
  const frontend::Descriptors back = kf.descriptors.expand();
  ASSERT_EQ(back.size(), features.descriptors.size());
  ASSERT_EQ(back.dimension(), features.descriptors.dimension());
  for (std::size_t i = 0; i < back.size(); ++i) {
    for (std::size_t d = 0; d < back.dimension(); ++d) {
      ASSERT_EQ(back.float_row(i)[d], features.descriptors.float_row(i)[d]) << i << ", " << d;
    }
  }
  // A float descriptor in 1 byte per value instead of 4.
  EXPECT_EQ(kf.descriptors.bytes(), back.size() * back.dimension());
}

}  // namespace
}  // namespace ekfslam::loop
