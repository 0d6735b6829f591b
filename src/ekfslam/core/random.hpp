#pragma once
// The seeded random source. Every random draw in ekfslam comes from one of these,
// created from an explicit seed and passed by reference: no globals, no clock seeds.

#include <cstddef>
#include <cstdint>
#include <random>
#include <span>

#include "ekfslam/core/types.hpp"

namespace ekfslam::core {

/// splitmix64's finalizer: a bijective 64-bit mix, for deriving independent seeds and hashes
/// (e.g. one seed per frame from a run's seed) without a shared generator.
constexpr std::uint64_t splitmix64(std::uint64_t z) {
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

class RandomSource {
 public:
  explicit RandomSource(std::uint64_t seed) : engine_(seed) {}

  /// Uniform in [0, 1).
  double uniform();
  /// Uniform in [lo, hi).
  double uniform(double lo, double hi);
  /// Uniform integer in [0, n); n must be > 0.
  std::size_t uniform_index(std::size_t n);
  /// Gaussian with the given mean and standard deviation (std::normal_distribution).
  double normal(double mean = 0.0, double stddev = 1.0);
  /// Gaussian by the Ziggurat method: the same distribution as normal(), another sequence of
  /// draws, several times cheaper (one engine draw and no logarithm in 99 % of the calls).
  /// For hot loops such as per-pixel sensor noise; normal() keeps the sequences that fix
  /// scene geometry and recorded results.
  double ziggurat_normal(double mean = 0.0, double stddev = 1.0);
  /// Fills `out` with standard-normal draws: exactly those of out.size() ziggurat_normal()
  /// calls in a row, leaving the engine where they leave it, without a call per draw.
  void ziggurat_normals(std::span<double> out);
  /// Three independent standard-normal draws scaled by stddev.
  Vec3 normal_vec3(double stddev = 1.0);
  /// A new independent source seeded from this one (for sub-tasks that need their own).
  RandomSource split();

  std::mt19937_64& engine() { return engine_; }

 private:
  std::mt19937_64 engine_;
};

}  // namespace ekfslam::core
