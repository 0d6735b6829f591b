#pragma once
// A small simulated ToF folder (sim::WallScene) written to disk for tests that run whole
// sequences.

#include <filesystem>

#include "ekfslam/core/random.hpp"
#include "ekfslam/io/tof_folder_writer.hpp"
#include "ekfslam/sim/wall_scene.hpp"

namespace ekfslam::test {

/// Writes the wall scene seen along `truth`, with `truth` as its ground truth, into `dir`
/// (must not exist or be empty).
inline void write_wall_dataset(const std::filesystem::path& dir, const io::Trajectory& truth,
                               std::uint64_t seed = 0) {
  core::RandomSource rng(seed);
  const sim::WallScene wall(rng);
  const camera::PinholeCamera camera(sim::sr4000_nominal_intrinsics());
  io::TofFolderWriter writer(dir, camera.intrinsics(), camera::RangeType::radial);
  for (const io::StampedPose& pose : truth) {
    writer.add(wall.render(camera, pose.T_world_cam, pose.timestamp, rng));
  }
  writer.write_ground_truth(truth);
}

/// Writes `frames` frames of the wall scene along sim::wall_trajectory() with ground truth.
inline void write_wall_dataset(const std::filesystem::path& dir, int frames,
                               std::uint64_t seed = 0) {
  write_wall_dataset(dir, sim::wall_trajectory(frames), seed);
}

}  // namespace ekfslam::test
