#pragma once
// A small simulated ToF folder (sim::WallScene) written to disk for tests that run whole
// sequences.

#include <filesystem>

#include "ekfslam/core/random.hpp"
#include "ekfslam/io/tof_folder_writer.hpp"
#include "ekfslam/sim/wall_scene.hpp"

namespace ekfslam::test {

/// Writes `frames` frames of the wall scene with ground truth into `dir` (must not exist
/// or be empty).
inline void write_wall_dataset(const std::filesystem::path& dir, int frames,
                               std::uint64_t seed = 0) {
  core::RandomSource rng(seed);
  const sim::WallScene wall(rng);
  const camera::PinholeCamera camera(sim::sr4000_nominal_intrinsics());
  io::TofFolderWriter writer(dir, camera.intrinsics(), camera::RangeType::radial);
  const io::Trajectory truth = sim::wall_trajectory(frames);
  for (const io::StampedPose& pose : truth) {
    writer.add(wall.render(camera, pose.T_world_cam, pose.timestamp, rng));
  }
  writer.write_ground_truth(truth);
}

}  // namespace ekfslam::test
