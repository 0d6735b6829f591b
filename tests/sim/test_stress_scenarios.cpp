// The stress suite's scenes (sim/scenarios.hpp): the low-texture room has fewer SIFT
// keypoints in its low-texture part, the untextured one nearly none, and both about as many as
// paper-indoor-7 elsewhere; the fast-turn loop
// turns several times faster than the paper's loops.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "ekfslam/frontend/feature_extractor.hpp"
#include "ekfslam/sim/scenarios.hpp"
#include "ekfslam/sim/simulation.hpp"
#include "ekfslam/sim/tof_camera.hpp"

namespace ekfslam::sim {
namespace {

/// SIFT keypoints of the frame at `pose`, averaged over 5 noise draws.
double mean_keypoints(const World& world, const io::StampedPose& pose) {
  // One detection pass on the amplitude as rendered: the scene's texture, not what adaptive
  // detection recovers from it. (Range-compensated, the untextured stretch is flat, and its
  // percentile stretch turns the sensor's noise into ~24 unrepeatable keypoints a frame:
  // docs/method.md, "The amplitude's range falloff".)
  frontend::FeatureConfig one_pass;
  one_pass.min_keypoints = 0;
  one_pass.intensity.range_compensation = frontend::RangeCompensation::none;
  frontend::FeatureExtractor sift{one_pass};
  const TofCamera camera{TofCameraConfig{}};
  constexpr std::uint64_t kSeeds = 5;
  std::size_t keypoints = 0;
  for (std::uint64_t seed = 0; seed < kSeeds; ++seed) {
    core::RandomSource rng = frame_noise_source(seed, 0);
    keypoints += sift.extract(camera.render(world.scene, pose.T_world_cam, pose.timestamp, rng))
                     .keypoints.size();
  }
  return static_cast<double>(keypoints) / kSeeds;
}

LoopPath path_of(const Scenario& scenario) {
  return LoopPath(scenario.shape, scenario.loop_length_m);
}

/// The largest change of the path's heading (the robot's yaw) from one frame to the next
/// when driven at `speed_mps` and `fps` [rad].
double largest_turn(const LoopPath& path, double speed_mps, double fps) {
  const double step = speed_mps / fps;
  double largest = 0.0;
  for (double s = 0.0; s < path.length(); s += step) {
    const Vec2 a = path.heading(s), b = path.heading(s + step);
    largest = std::max(largest, std::abs(std::atan2(a.x() * b.y() - a.y() * b.x(), a.dot(b))));
  }
  return largest;
}

TEST(StressScenarios, AreFoundByNameBesideThePapers) {
  EXPECT_EQ(scenarios().size(), 8u);
  ASSERT_EQ(stress_scenarios().size(), 3u);
  EXPECT_EQ(find_scenario("stress-lowtexture").low_texture_fraction, 0.4);
  EXPECT_EQ(find_scenario("stress-lowtexture").low_texture_contrast, 0.5);
  EXPECT_EQ(find_scenario("stress-notexture").low_texture_contrast, 0.0);
  EXPECT_EQ(find_scenario("stress-fastturn").kind, SceneKind::indoor);
  for (const Scenario& s : scenarios()) {
    EXPECT_EQ(s.low_texture_fraction, 0.0) << s.name;  // the paper's scenes stay textured
  }
}

TEST(StressScenarios, TheLowTextureStretchHasFewSiftKeypointsAndTheUntexturedNearlyNone) {
  const World textured = build_world(find_scenario("paper-indoor-7"));
  const World low = build_world(find_scenario("stress-lowtexture"));
  const World none = build_world(find_scenario("stress-notexture"));
  const io::Trajectory loop = loop_trajectory(low.path, low.terrain, RobotMount{}, 0.3, 10.0);
  // The same room and loop as paper-indoor-7.
  const io::Trajectory paper =
      loop_trajectory(textured.path, textured.terrain, RobotMount{}, 0.3, 10.0);
  ASSERT_EQ(loop.size(), paper.size());
  EXPECT_LT((loop[loop.size() / 2].T_world_cam.t - paper[paper.size() / 2].T_world_cam.t).norm(),
            1e-12);

  // At the loop's −X end, deep in the part with little or no texture.
  const auto far_end = std::min_element(loop.begin(), loop.end(),
                                        [](const io::StampedPose& a, const io::StampedPose& b) {
                                          return a.T_world_cam.t.x() < b.T_world_cam.t.x();
                                        });
  const double full = mean_keypoints(textured, *far_end);
  const double half = mean_keypoints(low, *far_end);
  const double flat = mean_keypoints(none, *far_end);
  EXPECT_LT(half, 0.6 * full) << half << " vs " << full;
  EXPECT_LT(flat, 0.5 * half) << flat << " vs " << half;
  EXPECT_LT(flat, 0.1 * full) << flat << " vs " << full;
  // At the start nothing of that part is in view: as many as in paper-indoor-7.
  const double start = mean_keypoints(low, loop.front());
  const double start_none = mean_keypoints(none, loop.front());
  const double start_textured = mean_keypoints(textured, loop.front());
  EXPECT_GT(start, 20.0);
  EXPECT_NEAR(start, start_textured, 0.2 * start_textured);
  EXPECT_NEAR(start_none, start_textured, 0.2 * start_textured);
}

TEST(StressScenarios, TheFastTurnLoopTurnsSeveralTimesFasterThanThePapers) {
  // As the stress suite drives them: 0.5 and 0.3 m/s, 10 frames/s.
  const double fast_turn = largest_turn(path_of(find_scenario("stress-fastturn")), 0.5, 10.0);
  for (const Scenario& paper : scenarios()) {
    const double paper_turn = largest_turn(path_of(paper), 0.3, 10.0);
    EXPECT_GT(fast_turn, 3.0 * paper_turn)
        << fast_turn << " vs " << paper_turn << " of " << paper.name;
  }
}

}  // namespace
}  // namespace ekfslam::sim
