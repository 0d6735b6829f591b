#pragma once
// Ground elevation of the simulated scenes: value-noise hills and roughness (outdoor) and
// elongated bumps like sand bags under mats (the paper's indoor mock terrain). A pure
// function of (x, z), so the mesh and the robot that drives on it agree.

#include <cstdint>
#include <vector>

#include "ekfslam/core/types.hpp"

namespace ekfslam::sim {

class Terrain {
 public:
  struct NoiseOctave {
    double wavelength_m;
    double amplitude_m;
    std::uint64_t seed;
  };
  /// A Gaussian bump of `height_m`, standard deviations `sigma_along_m`/`sigma_across_m`
  /// along/across the direction `angle_rad` (from +X towards +Z).
  struct Bump {
    double x, z;
    double sigma_along_m, sigma_across_m, angle_rad;
    double height_m;
  };

  void add_octave(const NoiseOctave& octave) { octaves_.push_back(octave); }
  void add_bump(const Bump& bump) { bumps_.push_back(bump); }

  /// Height above the reference plane [m] (up is positive; the world's Y points down).
  double elevation(double x, double z) const;
  /// Unit upward normal in the world frame (Y down: its y is negative).
  Vec3 up_normal(double x, double z) const;

 private:
  std::vector<NoiseOctave> octaves_;
  std::vector<Bump> bumps_;
};

}  // namespace ekfslam::sim
