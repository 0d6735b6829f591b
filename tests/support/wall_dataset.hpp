#pragma once
// A small simulated ToF sequence (sim::WallScene) for tests that run whole sequences: its
// frames in memory (to break them on purpose), or written to disk as a ToF folder.

#include <filesystem>
#include <vector>

#include "ekfslam/core/random.hpp"
#include "ekfslam/io/tof_folder_writer.hpp"
#include "ekfslam/sim/wall_scene.hpp"

namespace ekfslam::test {

/// The wall scene seen from every pose of `truth` (SR4000 nominal camera), the texture and
/// the sensor noise drawn from `seed`.
inline std::vector<io::Frame> render_wall_frames(const io::Trajectory& truth,
                                                 std::uint64_t seed = 0) {
  core::RandomSource rng(seed);
  const sim::WallScene wall(rng);
  const camera::PinholeCamera camera(sim::sr4000_nominal_intrinsics());
  std::vector<io::Frame> frames;
  frames.reserve(truth.size());
  for (const io::StampedPose& pose : truth) {
    frames.push_back(wall.render(camera, pose.T_world_cam, pose.timestamp, rng));
  }
  return frames;
}

/// Writes the wall scene seen along `truth`, with `truth` as its ground truth, into `dir`
/// (must not exist or be empty).
inline void write_wall_dataset(const std::filesystem::path& dir, const io::Trajectory& truth,
                               std::uint64_t seed = 0) {
  io::write_tof_folder(dir, sim::sr4000_nominal_intrinsics(), camera::RangeType::radial,
                       render_wall_frames(truth, seed), truth);
}

/// Writes `frames` frames of the wall scene along sim::wall_trajectory() with ground truth.
inline void write_wall_dataset(const std::filesystem::path& dir, int frames,
                               std::uint64_t seed = 0) {
  write_wall_dataset(dir, sim::wall_trajectory(frames), seed);
}

}  // namespace ekfslam::test
