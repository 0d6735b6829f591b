#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <sstream>

#include "ekfslam/core/error.hpp"
#include "ekfslam/core/quaternion.hpp"
#include "ekfslam/io/trajectory.hpp"
#include "io_fixtures.hpp"
#include "support/test_data.hpp"

namespace ekfslam::io {
namespace {

Trajectory sample_trajectory() {
  Trajectory trajectory;
  for (int i = 0; i < 5; ++i) {
    StampedPose pose;
    pose.timestamp = 1305031102.175304 + i / 30.0;
    pose.T_world_cam.t = Vec3(0.1 * i + 1.0 / 3.0, -2.0 / 7.0 * i, std::sqrt(2.0) * i);
    pose.T_world_cam.q = core::quat_from_rotation_vector(Vec3(0.1 * i, -0.2, 0.3 + i / 7.0));
    trajectory.push_back(pose);
  }
  return trajectory;
}

TEST(TumTrajectory, WriteThenReadIsLossless) {
  test::ScratchDir dir("trajectory");
  const Trajectory written = sample_trajectory();
  write_tum_trajectory(dir.path() / "traj.txt", written);
  const Trajectory read = read_tum_trajectory(dir.path() / "traj.txt");
  ASSERT_EQ(read.size(), written.size());
  for (std::size_t i = 0; i < read.size(); ++i) {
    EXPECT_EQ(read[i].timestamp, written[i].timestamp);
    EXPECT_EQ(read[i].T_world_cam.t, written[i].T_world_cam.t);
    EXPECT_EQ(read[i].T_world_cam.q, written[i].T_world_cam.q);
  }
}

TEST(TumTrajectory, FileOrderIsQxQyQzQw) {
  std::istringstream in("# comment\n\n1.5 1 2 3 0 0 0.6 0.8\n");
  const Trajectory trajectory = parse_tum_trajectory(in, "mem");
  ASSERT_EQ(trajectory.size(), 1u);
  EXPECT_DOUBLE_EQ(trajectory[0].timestamp, 1.5);
  EXPECT_EQ(trajectory[0].T_world_cam.t, Vec3(1, 2, 3));
  EXPECT_EQ(trajectory[0].T_world_cam.q, Quat(0.8, 0, 0, 0.6));  // [w, x, y, z]

  test::ScratchDir dir("trajectory_order");
  write_tum_trajectory(dir.path() / "t.txt", trajectory);
  const std::string text = test::read_text(dir.path() / "t.txt");
  EXPECT_NE(text.find("1.5 1 2 3 0 0 0.6 0.8\n"), std::string::npos) << text;
}

TEST(TumTrajectory, NormalizesQuaternions) {
  std::istringstream in("0 0 0 0 0 0 0 2\n1 0 0 0 0 0 3 4\n");
  const Trajectory trajectory = parse_tum_trajectory(in, "mem");
  ASSERT_EQ(trajectory.size(), 2u);
  EXPECT_EQ(trajectory[0].T_world_cam.q, Quat(1, 0, 0, 0));
  EXPECT_NEAR(trajectory[1].T_world_cam.q.norm(), 1.0, 1e-15);
  EXPECT_NEAR(trajectory[1].T_world_cam.q[3], 0.6, 1e-15);
}

void expect_parse_error(const std::string& text, const std::string& expected_location,
                        const std::string& expected_word) {
  std::istringstream in(text);
  try {
    parse_tum_trajectory(in, "traj.txt");
    FAIL() << "no InputError for: " << text;
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find(expected_location), std::string::npos) << message;
    EXPECT_NE(message.find(expected_word), std::string::npos) << message;
  }
}

TEST(TumTrajectory, MalformedLinesNameFileAndLine) {
  const std::string good = "# header\n0 0 0 0 0 0 0 1\n";
  expect_parse_error(good + "1 0 0 0 0 0 1\n", "traj.txt:3", "8 fields");
  expect_parse_error(good + "1 0 0 0 0 0 0 1 9\n", "traj.txt:3", "8 fields");
  expect_parse_error(good + "\n1 0 0 x 0 0 0 1\n", "traj.txt:4", "tz");
  expect_parse_error(good + "1 0 0 0 0 0 0 nan\n", "traj.txt:3", "qw");
  expect_parse_error(good + "1 0 0 0 0 0 0 0\n", "traj.txt:3", "quaternion is zero");
}

TEST(TumTrajectory, MissingFileNamesIt) {
  try {
    read_tum_trajectory("/nonexistent/ekfslam/traj.txt");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/ekfslam/traj.txt"), std::string::npos);
  }
  EXPECT_THROW(write_tum_trajectory("/nonexistent/ekfslam/out.txt", {}), InputError);
}

TEST(TumTrajectory, AFailedWriteIsAnErrorThatNamesTheFile) {
  if (!std::filesystem::exists("/dev/full")) {
    GTEST_SKIP() << "no /dev/full on this system";
  }
  try {
    write_tum_trajectory("/dev/full", sample_trajectory());  // opens, then every write fails
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("error while writing trajectory file '/dev/full'"),
              std::string::npos)
        << e.what();
  }
}

TEST(TumTrajectory, PathLength) {
  Trajectory trajectory(3);
  trajectory[1].T_world_cam.t = Vec3(3, 4, 0);
  trajectory[2].T_world_cam.t = Vec3(3, 4, 2);
  EXPECT_DOUBLE_EQ(path_length(trajectory), 7.0);
  EXPECT_DOUBLE_EQ(path_length({}), 0.0);
  EXPECT_DOUBLE_EQ(path_length(Trajectory(1)), 0.0);
}

}  // namespace
}  // namespace ekfslam::io
