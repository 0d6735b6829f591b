// Loops: exact closure, exact length, terrain following; terrain normals; meshes.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "ekfslam/core/error.hpp"
#include "ekfslam/core/quaternion.hpp"
#include "ekfslam/io/trajectory.hpp"
#include "ekfslam/sim/loop_trajectory.hpp"
#include "ekfslam/sim/scenarios.hpp"

namespace ekfslam::sim {
namespace {

LoopPath::Shape blob() {
  LoopPath::Shape s;
  s.aspect = 0.8;
  s.harmonic_amplitudes = {0.12, 0.05};
  s.harmonic_phases = {0.3, 1.1};
  return s;
}

TEST(LoopPath, HasTheRequestedLengthAndStartsAtTheOrigin) {
  for (const bool rounded_rectangle : {false, true}) {
    LoopPath::Shape shape = blob();
    if (rounded_rectangle) {
      shape.superellipse_exponent = 4.0;
    }
    const LoopPath path(shape, 37.27);
    EXPECT_NEAR(path.point(0.0).norm(), 0.0, 1e-12);
    double length = 0.0;
    constexpr int n = 20000;
    for (int i = 1; i <= n; ++i) {
      length += (path.point(37.27 * i / n) - path.point(37.27 * (i - 1) / n)).norm();
    }
    EXPECT_NEAR(length, 37.27, 0.01 * 37.27 / 100.0);  // within 0.01 %
    EXPECT_NEAR((path.point(37.27) - path.point(0.0)).norm(), 0.0, 1e-9);
  }
}

TEST(LoopTrajectory, ReturnsExactlyToItsStartAtTheRequestedSpeed) {
  Terrain terrain;
  terrain.add_octave({5.0, 0.3, 11});
  terrain.add_octave({1.0, 0.05, 12});
  const LoopPath path(blob(), 20.0);
  const RobotMount mount;
  const io::Trajectory truth = loop_trajectory(path, terrain, mount, 0.3, 10.0);
  ASSERT_EQ(truth.size(), 668u);  // round(20 / 0.03) + 1
  EXPECT_NEAR((truth.back().T_world_cam.t - truth.front().T_world_cam.t).norm(), 0.0, 1e-9);
  EXPECT_NEAR(core::rotation_angle_between(truth.back().T_world_cam.q, truth.front().T_world_cam.q),
              0.0, 1e-9);
  EXPECT_NEAR(truth.back().timestamp, 66.7, 1e-9);
  // The camera path is longer than the ground loop only by the terrain's relief.
  const double camera_path = io::path_length(truth);
  EXPECT_GT(camera_path, 19.9);
  EXPECT_LT(camera_path, 21.5);
}

TEST(LoopTrajectory, CameraSitsAboveTheGroundTiltedDownAndFollowsTheSlope) {
  Terrain flat;
  const LoopPath path(blob(), 20.0);
  const RobotMount mount;
  const core::Pose T0 = robot_camera_pose(path, flat, mount, 0.0);
  EXPECT_NEAR(T0.t.y(), -mount.camera_height_m, 1e-12);  // Y down: above ground is −y
  const Vec3 optical_axis = T0.rotation().col(2);
  EXPECT_NEAR(std::asin(optical_axis.y()), 30.0 * std::numbers::pi / 180.0, 1e-6);  // down
  // On a slope rising towards +Z the robot heading +Z pitches up by the slope under its
  // wheelbase, and the camera looks down by 30° less.
  LoopPath::Shape rectangle;
  rectangle.superellipse_exponent = 4.0;  // starts heading exactly +Z
  const LoopPath straight_start(rectangle, 20.0);
  Terrain hill;
  hill.add_bump({0.0, 10.0, 10.0, 10.0, 0.0, 2.0});
  const double rise =
      hill.elevation(0.0, 0.5 * mount.wheelbase_m) - hill.elevation(0.0, -0.5 * mount.wheelbase_m);
  const double pitch_up = std::atan2(rise, mount.wheelbase_m);
  ASSERT_GT(pitch_up, 0.1);
  const core::Pose T = robot_camera_pose(straight_start, hill, mount, 0.0);
  EXPECT_NEAR(std::asin(T.rotation().col(2).y()), 30.0 * std::numbers::pi / 180.0 - pitch_up, 1e-3);
  EXPECT_NEAR(T.rotation().col(0).y(), 0.0, 1e-6);  // no roll: the hill is symmetric in x
}

TEST(Terrain, NormalIsPerpendicularToTheSurface) {
  Terrain terrain;
  terrain.add_octave({3.0, 0.4, 5});
  terrain.add_bump({1.0, 2.0, 0.3, 0.1, 0.4, 0.08});
  for (const Vec2& p : {Vec2(0.3, 0.7), Vec2(1.0, 2.0), Vec2(-2.5, 4.1)}) {
    const Vec3 n = terrain.up_normal(p.x(), p.y());
    constexpr double h = 1e-4;
    const auto ground = [&](double x, double z) { return Vec3(x, -terrain.elevation(x, z), z); };
    const Vec3 tx = ground(p.x() + h, p.y()) - ground(p.x() - h, p.y());
    const Vec3 tz = ground(p.x(), p.y() + h) - ground(p.x(), p.y() - h);
    EXPECT_NEAR(n.dot(tx.normalized()), 0.0, 1e-5);
    EXPECT_NEAR(n.dot(tz.normalized()), 0.0, 1e-5);
    EXPECT_LT(n.y(), 0.0);  // up
  }
}

TEST(Scenarios, TheEightLoopsOfThePaperHaveItsLengths) {
  const std::vector<std::pair<std::string, double>> expected = {
      {"paper-outdoor-1", 37.27}, {"paper-outdoor-2", 39.17}, {"paper-outdoor-3", 44.53},
      {"paper-outdoor-4", 41.28}, {"paper-indoor-5", 19.72},  {"paper-indoor-6", 17.66},
      {"paper-indoor-7", 16.45},  {"paper-indoor-8", 17.59}};
  ASSERT_GE(scenarios().size(), expected.size());
  for (const auto& [name, length] : expected) {
    EXPECT_DOUBLE_EQ(find_scenario(name).loop_length_m, length);
  }
  EXPECT_THROW(find_scenario("paper-indoor-9"), ConfigError);
}

}  // namespace
}  // namespace ekfslam::sim
