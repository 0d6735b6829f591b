#include "ekfslam/pipeline/run_sequence.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <numbers>
#include <sstream>

#include "ekfslam/core/error.hpp"
#include "ekfslam/eval/trajectory_nees.hpp"
#include "ekfslam/pipeline/run_writer.hpp"
#include "support/test_data.hpp"
#include "support/wall_dataset.hpp"

namespace ekfslam::pipeline {
namespace {

std::string read_file(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::size_t count_lines(const std::string& text) {
  return static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n'));
}

TEST(FrameRange, ParsesTheThreeFormsAndRejectsTheRest) {
  EXPECT_EQ(parse_frame_range("3:10").begin, 3u);
  EXPECT_EQ(parse_frame_range("3:10").end, 10u);
  EXPECT_EQ(parse_frame_range("5:").begin, 5u);
  EXPECT_EQ(parse_frame_range("5:").end, FrameRange{}.end);
  EXPECT_EQ(parse_frame_range(":7").begin, 0u);
  EXPECT_EQ(parse_frame_range(":7").end, 7u);
  for (const char* bad : {"", "3", "a:b", "-1:4", "4:4", "9:2", "1:2x"}) {
    EXPECT_THROW(parse_frame_range(bad), ConfigError) << bad;
  }
}

TEST(MakeEstimator, UnknownMethodNamesTheKnownOnes) {
  try {
    make_estimator("slam9000", MethodConfig{}, core::Pose{}, 0);
    FAIL() << "no exception";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("vro"), std::string::npos) << e.what();
  }
}

TEST(InitialPose, IsTheGroundTruthPoseOrTheMountingTilt) {
  test::ScratchDir dir("initial_pose");
  test::write_wall_dataset(dir.path() / "wall", 4);
  const auto dataset = io::open_dataset(dir.path() / "wall");
  const auto& truth = *dataset->ground_truth();
  const core::Pose T2 = initial_pose(*dataset, 2, PipelineConfig{});
  EXPECT_EQ(T2.t, truth[2].T_world_cam.t);

  // Without ground truth at the frame's time: identity pitched by the tilt. −30° points
  // the optical axis down (+Y in the world) and forward.
  PipelineConfig config;
  config.mounting_tilt_deg = -30.0;
  config.max_time_difference_s = 0.0;
  test::ScratchDir other("initial_pose_tilt");
  std::filesystem::copy(dir.path() / "wall", other.path() / "wall",
                        std::filesystem::copy_options::recursive);
  std::filesystem::remove(other.path() / "wall" / "groundtruth.txt");
  const auto no_truth = io::open_dataset(other.path() / "wall");
  const core::Pose T0 = initial_pose(*no_truth, 0, config);
  const Vec3 optical_axis = T0.rotation() * Vec3::UnitZ();
  EXPECT_NEAR(optical_axis.y(), 0.5, 1e-12);
  EXPECT_NEAR(optical_axis.z(), std::sqrt(3.0) / 2.0, 1e-12);
  EXPECT_TRUE(T0.t.isZero());
}

class RunOnWall : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new test::ScratchDir("run_wall");
    test::write_wall_dataset(dir_->path() / "wall", 8);
  }
  static void TearDownTestSuite() { delete dir_; }

  // Runs vro with `seed` into `out` and returns the summary.
  static RunSummary run_vro(const std::filesystem::path& out, std::uint64_t seed,
                            FrameRange range = {}) {
    const auto dataset = io::open_dataset(dir_->path() / "wall");
    const auto estimator =
        make_estimator("vro", MethodConfig{}, initial_pose(*dataset, range.begin, {}), seed);
    RunWriter writer(out);
    const RunSummary summary = run_sequence(*dataset, *estimator, range, writer);
    writer.finish(summary, {{"seed", seed}});
    return summary;
  }

  static test::ScratchDir* dir_;
};
test::ScratchDir* RunOnWall::dir_ = nullptr;

TEST_F(RunOnWall, WritesEveryFileWithOnePosePerFrame) {
  test::ScratchDir out("run_out");
  const RunSummary s = run_vro(out.path() / "a", 0);
  EXPECT_EQ(s.method, "vro");
  EXPECT_EQ(s.frames, 8u);
  EXPECT_EQ(s.steps, 8u);
  EXPECT_EQ(s.vro_failures, 0u);
  EXPECT_GT(s.fps, 0.0);
  EXPECT_GT(s.cpu_ms_per_frame, 0.0);
  EXPECT_LE(s.cpu_ms_per_frame, s.ms_per_frame * 1.01);  // one thread
  ASSERT_EQ(s.ms_per_stage.size(), 4u);
  EXPECT_EQ(s.ms_per_stage[0].first, "features");

  const auto trajectory = io::read_tum_trajectory(out.path() / "a" / "trajectory.txt");
  ASSERT_EQ(trajectory.size(), 8u);
  const auto truth = io::read_tum_trajectory(dir_->path() / "wall" / "groundtruth.txt");
  EXPECT_EQ(trajectory[0].T_world_cam.t, truth[0].T_world_cam.t);  // starts on the truth
  // Dead reckoning over 7 steps of ~2 cm each at 2 cm range noise: within a few cm.
  EXPECT_LT((trajectory.back().T_world_cam.t - truth.back().T_world_cam.t).norm(), 0.06);

  const std::string log = read_file(out.path() / "a" / "log.jsonl");
  EXPECT_EQ(count_lines(log), 8u);
  const auto first = nlohmann::json::parse(log.substr(0, log.find('\n')));
  for (const char* key : {"index", "timestamp", "keypoints", "matches", "inliers", "vro_failed",
                          "vro_retried", "vro_guided", "vro_guided_prior", "ms_per_stage"}) {
    EXPECT_TRUE(first.contains(key)) << key;
  }
  EXPECT_EQ(first.value("vro_guided", true), false);  // nothing failed: no guided retry
  EXPECT_EQ(first.value("vro_guided_prior", ""), "none");
  // Every pose but the first (given, so exact) has a covariance, and the NEES of this short
  // dead-reckoning run against the truth is of a sensible size.
  const io::PoseCovariances covariances =
      io::read_pose_covariances(out.path() / "a" / "pose_covariance.txt");
  ASSERT_EQ(covariances.size(), 8u);
  for (std::size_t i = 0; i < covariances.size(); ++i) {
    EXPECT_EQ(covariances[i].timestamp, trajectory[i].timestamp);
  }
  const eval::TrajectoryNees nees = eval::evaluate_nees(truth, trajectory, covariances);
  EXPECT_EQ(nees.poses, 7u);
  EXPECT_EQ(nees.skipped, 1u);
  // Measured 2.97 (6 dof): neither overconfident (≫ 6) nor inflated (≪ 6).
  EXPECT_GT(nees.pose.mean, 0.5);
  EXPECT_LT(nees.pose.mean, 12.0);

  const auto summary = nlohmann::json::parse(read_file(out.path() / "a" / "summary.json"));
  for (const char* key :
       {"method", "frames", "vro_failures", "ms_per_frame", "ms_per_stage", "fps", "seed"}) {
    EXPECT_TRUE(summary.contains(key)) << key;
  }
}

TEST_F(RunOnWall, SameSeedGivesAnIdenticalTrajectory) {
  test::ScratchDir out("run_seed");
  run_vro(out.path() / "a", 3);
  run_vro(out.path() / "b", 3);
  EXPECT_EQ(read_file(out.path() / "a" / "trajectory.txt"),
            read_file(out.path() / "b" / "trajectory.txt"));
}

TEST_F(RunOnWall, AFrameRangeRunsOnlyThoseFrames) {
  test::ScratchDir out("run_range");
  const RunSummary s = run_vro(out.path() / "r", 0, parse_frame_range("2:5"));
  EXPECT_EQ(s.frames, 3u);
  const auto trajectory = io::read_tum_trajectory(out.path() / "r" / "trajectory.txt");
  ASSERT_EQ(trajectory.size(), 3u);
  const auto truth = io::read_tum_trajectory(dir_->path() / "wall" / "groundtruth.txt");
  EXPECT_EQ(trajectory[0].T_world_cam.t, truth[2].T_world_cam.t);
}

TEST(RunSequence, ACorruptFrameIsLoggedAndTheOthersGetPoses) {
  test::ScratchDir dir("run_corrupt");
  const auto data = dir.path() / "wall";
  test::write_wall_dataset(data, 5);
  // Overwrite frame 2's intensity PNG with garbage.
  const auto dataset_before = io::open_dataset(data);
  std::filesystem::path victim;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(data)) {
    const auto name = entry.path().filename().string();
    if (entry.path().extension() == ".png" && name.find("000002") != std::string::npos) {
      victim = entry.path();
      break;
    }
  }
  ASSERT_FALSE(victim.empty());
  std::ofstream(victim, std::ios::trunc) << "not a png";

  const auto dataset = io::open_dataset(data);
  const auto estimator = make_estimator("vro", MethodConfig{}, initial_pose(*dataset, 0, {}), 0);
  RunWriter writer(dir.path() / "out");
  const RunSummary s = run_sequence(*dataset, *estimator, {}, writer);
  writer.finish(s, {});
  EXPECT_EQ(s.frame_errors, 1u);
  EXPECT_EQ(s.steps, 4u);
  EXPECT_EQ(io::read_tum_trajectory(dir.path() / "out" / "trajectory.txt").size(), 4u);
  const std::string log = read_file(dir.path() / "out" / "log.jsonl");
  EXPECT_NE(log.find("frame_error"), std::string::npos);
}

TEST(RunWriter, AnUnwritableOutputFolderIsAClearError) {
  test::ScratchDir dir("run_unwritable");
  const auto file = dir.path() / "a_file";
  std::ofstream(file) << "x";
  try {
    RunWriter writer(file / "out");
    FAIL() << "no exception";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("--out"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace ekfslam::pipeline
