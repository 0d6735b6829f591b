// End-to-end timing of one VRO step (features of a new frame, matching against the
// previous one, RANSAC, bootstrap covariance), single-threaded, on:
//   sr4000/...   two real SR4000 frames (176×144), when ../shared/data is present
//   wall/...     two simulated SR4000-sized frames of the textured wall (always)
//   7scenes/...  two real Kinect frames (640×480), when ../shared/data is present
// Each iteration processes the other frame of the pair, so every iteration is a full step.
// Counters: the mean ms of each stage and the keypoints and inliers of a step.
//
// Run with `make bench` (Release build).

#include <benchmark/benchmark.h>

#include <opencv2/core/utility.hpp>

#include <array>
#include <filesystem>
#include <optional>

#include "ekfslam/core/process_memory.hpp"
#include "ekfslam/frontend/visual_range_odometry.hpp"
#include "ekfslam/io/dataset.hpp"
#include "ekfslam/sim/wall_scene.hpp"
#include "shared_data.hpp"

namespace {

using namespace ekfslam;

std::optional<std::array<io::Frame, 2>> dataset_pair(const std::string& relative, std::size_t first,
                                                     std::size_t second) {
  const auto path = bench::shared_data() / relative;
  if (!std::filesystem::exists(path)) {
    return std::nullopt;
  }
  const auto dataset = io::open_dataset(path);
  return std::array<io::Frame, 2>{dataset->frame(first), dataset->frame(second)};
}

std::array<io::Frame, 2> wall_pair() {
  core::RandomSource rng(0);
  const sim::WallScene wall(rng);
  const camera::PinholeCamera camera(sim::sr4000_nominal_intrinsics());
  const io::Trajectory truth = sim::wall_trajectory(2);
  return {wall.render(camera, truth[0].T_world_cam, truth[0].timestamp, rng),
          wall.render(camera, truth[1].T_world_cam, truth[1].timestamp, rng)};
}

void run_steps(benchmark::State& state, const std::array<io::Frame, 2>& frames,
               frontend::FeatureType type) {
  cv::setNumThreads(1);
  frontend::VroConfig config;
  config.features.type = type;
  frontend::VisualRangeOdometry vro(config);
  core::RandomSource rng(1);
  vro.process(frames[0], rng);
  std::size_t i = 1, steps = 0, keypoints = 0, inliers = 0;
  frontend::VroTiming sum;
  for (auto _ : state) {
    const frontend::VroResult r = vro.process(frames[i], rng);
    i = 1 - i;
    ++steps;
    keypoints += r.keypoints;
    inliers += r.inliers;
    sum.features_ms += r.timing.features_ms;
    sum.matching_ms += r.timing.matching_ms;
    sum.ransac_ms += r.timing.ransac_ms;
    sum.covariance_ms += r.timing.covariance_ms;
  }
  const double n = static_cast<double>(steps);
  state.counters["features_ms"] = sum.features_ms / n;
  state.counters["matching_ms"] = sum.matching_ms / n;
  state.counters["ransac_ms"] = sum.ransac_ms / n;
  state.counters["covariance_ms"] = sum.covariance_ms / n;
  state.counters["keypoints"] = static_cast<double>(keypoints) / n;
  state.counters["inliers"] = static_cast<double>(inliers) / n;
}

void BM_VroStep(benchmark::State& state, const char* source, frontend::FeatureType type) {
  static std::optional<std::array<io::Frame, 2>> sr4000, scenes;
  static std::optional<std::array<io::Frame, 2>> wall;
  std::optional<std::array<io::Frame, 2>>* frames = nullptr;
  const std::string name = source;
  if (name == "sr4000") {
    if (!sr4000)
      sr4000 = dataset_pair("sr4000_samples/Y2", 0, 1);
    frames = &sr4000;
  } else if (name == "7scenes") {
    if (!scenes)
      scenes = dataset_pair("7scenes_1000", 0, 1);
    frames = &scenes;
  } else {
    if (!wall)
      wall = wall_pair();
    frames = &wall;
  }
  if (!*frames) {
    state.SkipWithError("shared data not found (set EKFSLAM_DATA_DIR)");
    return;
  }
  run_steps(state, **frames, type);
}

BENCHMARK_CAPTURE(BM_VroStep, sr4000_sift, "sr4000", frontend::FeatureType::sift)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_VroStep, sr4000_orb, "sr4000", frontend::FeatureType::orb)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_VroStep, wall176_sift, "wall", frontend::FeatureType::sift)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_VroStep, wall176_orb, "wall", frontend::FeatureType::orb)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_VroStep, 7scenes640_sift, "7scenes", frontend::FeatureType::sift)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_VroStep, 7scenes640_orb, "7scenes", frontend::FeatureType::orb)
    ->Unit(benchmark::kMillisecond);

}  // namespace

int main(int argc, char** argv) {
  core::retain_freed_memory();  // as the ekfslam app does
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
