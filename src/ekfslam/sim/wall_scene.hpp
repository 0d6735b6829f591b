#pragma once
// The smallest simulated scene: a textured wall in front of an SR4000-sized ToF camera,
// with a known trajectory. Used by the sample dataset of `make demo` and by tests; the full
// simulator (indoor/outdoor scenes, ray casting, SR4000 noise model) builds on sim/ later.

#include <cstdint>
#include <vector>

#include "ekfslam/camera/pinhole_camera.hpp"
#include "ekfslam/core/pose.hpp"
#include "ekfslam/core/random.hpp"
#include "ekfslam/io/frame.hpp"
#include "ekfslam/io/trajectory.hpp"

namespace ekfslam::sim {

/// SR4000 nominal camera: 176×144, field of view 43.6° × 34.6°, no distortion.
camera::CameraIntrinsics sr4000_nominal_intrinsics();

/// The plane z = wall_z of the world, carrying a multi-scale albedo texture.
class WallScene {
 public:
  /// `rng` draws the texture (wave directions and phases).
  WallScene(core::RandomSource& rng, double wall_z = 2.5);

  /// Albedo in [0.2, 1] at wall coordinates (x, y) [m].
  double albedo(double x, double y) const;

  /// A ToF frame of the wall seen from T_world_cam: amplitude ∝ albedo · cos(incidence) /
  /// range² (16-bit), radial range with noise growing as the amplitude falls, confidence
  /// from the amplitude; pixels whose ray misses the wall are invalid (0). `rng` draws the
  /// sensor noise.
  io::Frame render(const camera::PinholeCamera& camera, const core::Pose& T_world_cam,
                   double timestamp, core::RandomSource& rng) const;

 private:
  struct Wave {
    double kx, ky, phase;
  };
  double wall_z_;
  std::vector<Wave> waves_;
};

/// A smooth trajectory in front of the wall (slide right at 0.2 m/s, approach at 0.1 m/s,
/// pan slowly), `frames` poses at `fps`.
io::Trajectory wall_trajectory(int frames, double fps = 10.0);

}  // namespace ekfslam::sim
