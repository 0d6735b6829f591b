#include "ekfslam/sim/loop_renderer.hpp"

#include "ekfslam/core/stopwatch.hpp"

namespace ekfslam::sim {
namespace {

World timed_build(const Scenario& scenario, double& build_ms) {
  const core::TimePoint start = core::now();
  World world = build_world(scenario);
  build_ms = core::ms_since(start);
  return world;
}

}  // namespace

LoopRenderer::LoopRenderer(const Scenario& scenario, const SimulationOptions& options)
    : camera_(options.camera),
      seed_(options.seed),
      fps_(options.fps),
      world_(timed_build(scenario, build_ms_)),
      loop_(loop_trajectory(world_.path, world_.terrain, options.mount, options.speed_mps,
                            options.fps)) {}

io::StampedPose LoopRenderer::pose(std::size_t k) const {
  if (k < loop_.size()) {
    return loop_[k];
  }
  const std::size_t frames_per_lap = loop_.size() - 1;  // the last frame is the next lap's first
  return {static_cast<double>(k) / fps_, loop_[k % frames_per_lap].T_world_cam};
}

io::Frame LoopRenderer::render(std::size_t k) const {
  core::RandomSource rng = frame_noise_source(seed_, k);
  const io::StampedPose at = pose(k);
  return camera_.render(world_.scene, at.T_world_cam, at.timestamp, rng);
}

}  // namespace ekfslam::sim
