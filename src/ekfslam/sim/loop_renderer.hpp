#pragma once
// A scenario's loop rendered frame by frame in memory: the frames simulate() writes to a
// ToF folder, without the files (benchmarks, long runs). Past the loop's last frame the
// robot drives the loop again, lap after lap.

#include <cstddef>

#include "ekfslam/io/frame.hpp"
#include "ekfslam/io/trajectory.hpp"
#include "ekfslam/sim/scenarios.hpp"
#include "ekfslam/sim/simulation.hpp"
#include "ekfslam/sim/tof_camera.hpp"

namespace ekfslam::sim {

class LoopRenderer {
 public:
  /// Builds the scenario's world and its loop at options.speed_mps and options.fps (the
  /// loop is whole: options.max_frames does not shorten it).
  LoopRenderer(const Scenario& scenario, const SimulationOptions& options);

  /// One lap: a pose per frame, the last back at the first one's pose.
  const io::Trajectory& loop() const { return loop_; }
  /// Timestamp and pose of frame k: loop()[k] for k < loop().size(), then the laps that
  /// follow, the robot passing the start every loop().size() − 1 frames, k / fps seconds
  /// after the first frame.
  io::StampedPose pose(std::size_t k) const;
  /// Frame k at pose(k), its noise drawn from frame_noise_source(options.seed, k): the
  /// same frame whatever else was rendered before it.
  io::Frame render(std::size_t k) const;

  const World& world() const { return world_; }
  const TofCamera& camera() const { return camera_; }
  /// Time to build the world (meshes, acceleration structure) [ms].
  double build_ms() const { return build_ms_; }

 private:
  TofCamera camera_;
  std::uint64_t seed_;
  double fps_;
  double build_ms_ = 0.0;
  World world_;
  io::Trajectory loop_;
};

}  // namespace ekfslam::sim
