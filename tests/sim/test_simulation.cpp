// Whole scenarios: files written, determinism in the seed, and images SIFT can track.

#include <gtest/gtest.h>

#include <fstream>
#include <iterator>
#include <string>

#include <opencv2/core.hpp>

#include "ekfslam/core/error.hpp"
#include "ekfslam/frontend/feature_extractor.hpp"
#include "ekfslam/io/dataset.hpp"
#include "ekfslam/sim/simulation.hpp"
#include "support/test_data.hpp"

namespace ekfslam::sim {
namespace {

std::string read_bytes(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

/// Every file of `a` has the same bytes in `b`.
bool same_files(const std::filesystem::path& a, const std::filesystem::path& b) {
  std::size_t files = 0;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(a)) {
    if (entry.is_regular_file()) {
      const auto other = b / std::filesystem::relative(entry.path(), a);
      if (!std::filesystem::exists(other) || read_bytes(entry.path()) != read_bytes(other)) {
        return false;
      }
      ++files;
    }
  }
  return files > 0;
}

SimulationOptions short_run(std::uint64_t seed) {
  SimulationOptions options;
  options.seed = seed;
  options.max_frames = 4;
  return options;
}

TEST(Simulation, SameSeedGivesIdenticalFilesAndAnotherSeedOtherNoise) {
  test::ScratchDir dir("sim_seed");
  const Scenario& scenario = find_scenario("paper-indoor-7");
  simulate(scenario, dir.path() / "a", short_run(5));
  simulate(scenario, dir.path() / "b", short_run(5));
  simulate(scenario, dir.path() / "c", short_run(6));
  EXPECT_TRUE(same_files(dir.path() / "a", dir.path() / "b"));
  EXPECT_FALSE(same_files(dir.path() / "a", dir.path() / "c"));
  // The ground truth does not depend on the noise seed.
  EXPECT_EQ(read_bytes(dir.path() / "a" / "groundtruth.txt"),
            read_bytes(dir.path() / "c" / "groundtruth.txt"));
}

TEST(Simulation, WritesADatasetTheReadersOpenWithGroundTruth) {
  test::ScratchDir dir("sim_open");
  const SimulationStats stats =
      simulate(find_scenario("paper-outdoor-1"), dir.path() / "d", short_run(0));
  EXPECT_EQ(stats.frames, 4u);
  const auto dataset = io::open_dataset(dir.path() / "d");
  ASSERT_EQ(dataset->size(), 4u);
  ASSERT_TRUE(dataset->ground_truth());
  EXPECT_EQ(dataset->ground_truth()->size(), 4u);
  EXPECT_EQ(dataset->range_type(), camera::RangeType::radial);
  EXPECT_NEAR(dataset->camera().intrinsics().k1, TofCameraConfig{}.intrinsics.k1, 1e-9);
  const io::Frame frame = dataset->frame(2);
  EXPECT_NEAR(frame.timestamp, 0.2, 1e-9);
  EXPECT_GT(cv::countNonZero(frame.range), 176 * 144 / 2);
}

TEST(Simulation, EveryScenarioGivesImagesWithTrackableSiftFeatures) {
  frontend::FeatureExtractor sift{frontend::FeatureConfig{}};
  const TofCamera camera{TofCameraConfig{}};
  for (const Scenario& scenario : scenarios()) {
    const World world = build_world(scenario);
    const io::Trajectory truth =
        loop_trajectory(world.path, world.terrain, RobotMount{}, 0.3, 10.0);
    // A frame a third of the way round: turning or not, the ground must carry features.
    const io::StampedPose& pose = truth[truth.size() / 3];
    // The count over several noise draws: on paper-indoor-7's frame it spreads over 19–32
    // keypoints with the noise seed (mean 25; the others 53–103), so one draw says little.
    constexpr std::uint64_t kSeeds = 5;
    std::size_t keypoints = 0;
    for (std::uint64_t seed = 0; seed < kSeeds; ++seed) {
      core::RandomSource rng = frame_noise_source(seed, 0);
      const io::Frame frame = camera.render(world.scene, pose.T_world_cam, pose.timestamp, rng);
      keypoints += sift.extract(frame).keypoints.size();
      EXPECT_GT(cv::countNonZero(frame.range), 176 * 144 * 3 / 4) << scenario.name;
    }
    // Real SR4000 frames of the shared data give 59–70 SIFT keypoints.
    EXPECT_GT(keypoints / kSeeds, 20u) << scenario.name;
  }
}

TEST(Simulation, RefusesANonEmptyOutputFolder) {
  test::ScratchDir dir("sim_refuse");
  std::ofstream(dir.path() / "something.txt") << "x";
  EXPECT_THROW(simulate(find_scenario("paper-indoor-5"), dir.path(), short_run(0)), InputError);
}

}  // namespace
}  // namespace ekfslam::sim
