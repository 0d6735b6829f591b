#include "ekfslam/sim/albedo_texture.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "ekfslam/core/random.hpp"

namespace ekfslam::sim {
namespace {

using core::splitmix64;

/// The hash of lattice point (i, j).
std::uint64_t lattice_hash(std::int64_t i, std::int64_t j, std::uint64_t seed) {
  return splitmix64(seed ^ splitmix64(static_cast<std::uint64_t>(i) * 0x9E3779B97F4A7C15ULL +
                                      static_cast<std::uint64_t>(j) * 0xC2B2AE3D27D4EB4FULL));
}

/// Uniform in [0, 1) at lattice point (i, j).
double lattice(std::int64_t i, std::int64_t j, std::uint64_t seed) {
  return static_cast<double>(lattice_hash(i, j, seed) >> 11) * (1.0 / 9007199254740992.0);
}

double fade(double t) {
  return t * t * t * (t * (6.0 * t - 15.0) + 10.0);
}

struct Octave {
  double wavelength;  // metres
  double weight;
};
// Pink-ish spectrum: finer octaves weigh less, but still carry SIFT-scale detail.
constexpr std::array<Octave, 6> kSmoothOctaves = {
    {{1.0, 1.0}, {0.5, 0.8}, {0.25, 0.6}, {0.12, 0.5}, {0.06, 0.4}, {0.03, 0.3}}};
// Mosaics of sharp-edged patches (stones, gravel, the weave of a mat): the corners and
// blobs SIFT locks onto.
constexpr std::array<Octave, 3> kCellOctaves = {{{0.2, 0.9}, {0.08, 0.9}, {0.035, 0.8}}};

/// 0 below 2 footprints, 1 above 4: the pixel integrates detail finer than itself away.
double visibility(double wavelength, double footprint) {
  return std::clamp((wavelength / std::max(footprint, 1e-6) - 2.0) / 2.0, 0.0, 1.0);
}

}  // namespace

double value_noise(double x, double y, std::uint64_t seed) {
  const double fx = std::floor(x), fy = std::floor(y);
  const auto i = static_cast<std::int64_t>(fx), j = static_cast<std::int64_t>(fy);
  const double u = fade(x - fx), v = fade(y - fy);
  const double a = lattice(i, j, seed), b = lattice(i + 1, j, seed);
  const double c = lattice(i, j + 1, seed), d = lattice(i + 1, j + 1, seed);
  return (a + (b - a) * u) + ((c + (d - c) * u) - (a + (b - a) * u)) * v;
}

double cell_noise(double x, double y, std::uint64_t seed) {
  const double fx = std::floor(x), fy = std::floor(y);
  const auto i = static_cast<std::int64_t>(fx), j = static_cast<std::int64_t>(fy);
  double best = 1e9;
  std::uint64_t best_hash = 0;
  for (std::int64_t dj = -1; dj <= 1; ++dj) {
    for (std::int64_t di = -1; di <= 1; ++di) {
      const std::uint64_t h = lattice_hash(i + di, j + dj, seed);
      // The cell's jittered centre from two 16-bit fields of the hash.
      const double cx = static_cast<double>(i + di) + static_cast<double>(h & 0xFFFF) / 65536.0;
      const double cy =
          static_cast<double>(j + dj) + static_cast<double>((h >> 16) & 0xFFFF) / 65536.0;
      const double d = (cx - x) * (cx - x) + (cy - y) * (cy - y);
      if (d < best) {
        best = d;
        best_hash = h;
      }
    }
  }
  return static_cast<double>(best_hash >> 40) / 16777216.0;
}

double albedo(const Material& material, const Vec3& p, const Vec3& n, double footprint) {
  const Vec3 a = n.cwiseAbs();
  double s = 0.0, t = 0.0;
  if (a.y() >= a.x() && a.y() >= a.z()) {
    s = p.x(), t = p.z();
  } else if (a.z() >= a.x()) {
    s = p.x(), t = p.y();
  } else {
    s = p.z(), t = p.y();
  }
  double sum = 0.0, total = 0.0;
  std::uint64_t octave_seed = material.seed;
  // Each octave with its own seed; the smooth ones first, then the mosaics.
  const auto add_octaves = [&](const auto& octaves,
                               double (*noise)(double, double, std::uint64_t)) {
    for (const Octave& o : octaves) {
      octave_seed = splitmix64(octave_seed + 0x632BE59BD9B4E019ULL);
      total += o.weight;
      if (const double visible = visibility(o.wavelength, footprint); visible > 0.0) {
        sum += visible * o.weight * (noise(s / o.wavelength, t / o.wavelength, octave_seed) - 0.5);
      }
    }
  };
  add_octaves(kSmoothOctaves, &value_noise);
  add_octaves(kCellOctaves, &cell_noise);
  // sum/total is within ±0.5 and mostly within ±0.15: stretch it to the material's contrast.
  const double texture = std::tanh(4.0 * sum / total);
  return std::clamp(material.albedo * (1.0 + material.contrast * texture), 0.02, 1.0);
}

}  // namespace ekfslam::sim
