#include "ekfslam/sim/albedo_texture.hpp"

#include <algorithm>
#include <cmath>

#include "ekfslam/core/random.hpp"

namespace ekfslam::sim {
namespace {

using core::splitmix64;
using LatticeSquare = AlbedoSampler::LatticeSquare;
using CellNeighbourhood = AlbedoSampler::CellNeighbourhood;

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
  constexpr Octave(double wavelength_m, double weight_) noexcept
      : wavelength(wavelength_m), frequency(1.0 / wavelength_m), weight(weight_) {}
  double wavelength;  // metres
  double frequency;   // 1 / wavelength: texture coordinates are multiplied, not divided
  double weight;
};
// Pink-ish spectrum: finer octaves weigh less, but still carry SIFT-scale detail.
constexpr std::array<Octave, AlbedoSampler::kSmoothOctaveCount> kSmoothOctaves = {
    {{1.0, 1.0}, {0.5, 0.8}, {0.25, 0.6}, {0.12, 0.5}, {0.06, 0.4}, {0.03, 0.3}}};
// Mosaics of sharp-edged patches (stones, gravel, the weave of a mat): the corners and
// blobs SIFT locks onto.
constexpr std::array<Octave, AlbedoSampler::kCellOctaveCount> kCellOctaves = {
    {{0.2, 0.9}, {0.08, 0.9}, {0.035, 0.8}}};

/// The sum of all octave weights, smooth ones first (the order albedo() adds them in).
constexpr double total_weight() {
  double total = 0.0;
  for (const Octave& o : kSmoothOctaves) {
    total += o.weight;
  }
  for (const Octave& o : kCellOctaves) {
    total += o.weight;
  }
  return total;
}

/// 0 below 2 footprints, 1 above 4: the pixel integrates detail finer than itself away.
double visibility(double wavelength, double inverse_footprint) {
  return std::clamp((wavelength * inverse_footprint - 2.0) / 2.0, 0.0, 1.0);
}

/// tanh from one exp(): glibc's tanh goes through its several times slower expm1. Absolute
/// error below 1e-15, far below anything a 16-bit amplitude shows.
double tanh_from_exp(double x) {
  const double e = std::exp(-2.0 * std::abs(x));
  return std::copysign((1.0 - e) / (1.0 + e), x);
}

/// ⌊x⌋ for |x| < 2⁶³, inline: without SSE4.1, std::floor is a library call, and the calls
/// (two per octave and pixel) cost more than the noise around them.
std::int64_t floor_to_integer(double x) {
  const auto truncated = static_cast<std::int64_t>(x);
  return static_cast<double>(truncated) > x ? truncated - 1 : truncated;
}

/// The lattice cell (⌊x⌋, ⌊y⌋) holding (x, y).
struct Cell {
  std::int64_t i, j;
};
Cell cell_of(double x, double y) {
  return {floor_to_integer(x), floor_to_integer(y)};
}

LatticeSquare lattice_square(Cell cell, std::uint64_t seed) {
  const auto [i, j] = cell;
  return {i,
          j,
          seed,
          {lattice(i, j, seed), lattice(i + 1, j, seed), lattice(i, j + 1, seed),
           lattice(i + 1, j + 1, seed)}};
}

/// value_noise at (x, y) inside `square`.
double interpolate(const LatticeSquare& square, double x, double y) {
  const double u = fade(x - static_cast<double>(square.i));
  const double v = fade(y - static_cast<double>(square.j));
  const auto [a, b, c, d] = square.corner;
  return (a + (b - a) * u) + ((c + (d - c) * u) - (a + (b - a) * u)) * v;
}

CellNeighbourhood cell_neighbourhood(Cell cell, std::uint64_t seed) {
  CellNeighbourhood cells{cell.i, cell.j, seed, {}, {}, {}};
  std::size_t k = 0;
  for (std::int64_t dj = -1; dj <= 1; ++dj) {
    for (std::int64_t di = -1; di <= 1; ++di, ++k) {
      const std::uint64_t h = lattice_hash(cell.i + di, cell.j + dj, seed);
      // The cell's jittered centre from two 16-bit fields of the hash, its value from the top.
      cells.x[k] = static_cast<double>(cell.i + di) + static_cast<double>(h & 0xFFFF) / 65536.0;
      cells.y[k] =
          static_cast<double>(cell.j + dj) + static_cast<double>((h >> 16) & 0xFFFF) / 65536.0;
      cells.value[k] = static_cast<double>(h >> 40) / 16777216.0;
    }
  }
  return cells;
}

/// cell_noise at (x, y) inside the centre cell of `cells`: the value of the nearest point.
double nearest_value(const CellNeighbourhood& cells, double x, double y) {
  double best = 1e9, value = 0.0;
  for (std::size_t k = 0; k < cells.x.size(); ++k) {
    const double d = (cells.x[k] - x) * (cells.x[k] - x) + (cells.y[k] - y) * (cells.y[k] - y);
    // Selects rather than branches: which point is nearest is unpredictable.
    const bool nearer = d < best;
    best = nearer ? d : best;
    value = nearer ? cells.value[k] : value;
  }
  return value;
}

/// The cells around (x, y) for `seed`: from `cache` when it holds them, else hashed anew
/// (and kept there).
template <class Cells, class Make>
const Cells& cached(std::optional<Cells>& cache, double x, double y, std::uint64_t seed,
                    Make make) {
  const Cell cell = cell_of(x, y);
  if (!cache || cache->i != cell.i || cache->j != cell.j || cache->seed != seed) {
    cache = make(cell, seed);
  }
  return *cache;
}

/// (s, t): the texture coordinates in the coordinate plane most facing the normal.
std::array<double, 2> triplanar_coordinates(const Vec3& p, const Vec3& n) {
  const Vec3 a = n.cwiseAbs();
  if (a.y() >= a.x() && a.y() >= a.z()) {
    return {p.x(), p.z()};
  }
  if (a.z() >= a.x()) {
    return {p.x(), p.y()};
  }
  return {p.z(), p.y()};
}

}  // namespace

double value_noise(double x, double y, std::uint64_t seed) {
  return interpolate(lattice_square(cell_of(x, y), seed), x, y);
}

double cell_noise(double x, double y, std::uint64_t seed) {
  return nearest_value(cell_neighbourhood(cell_of(x, y), seed), x, y);
}

double albedo(const Material& material, const Vec3& p, const Vec3& n, double footprint) {
  return AlbedoSampler().albedo(material, p, n, footprint);
}

const AlbedoSampler::OctaveSeeds& AlbedoSampler::octave_seeds(std::uint64_t material_seed) {
  if (material_seed_ != material_seed) {
    // Each octave with its own seed; the smooth ones first, then the mosaics.
    std::uint64_t seed = material_seed;
    for (std::uint64_t& s : octave_seeds_) {
      seed = splitmix64(seed + 0x632BE59BD9B4E019ULL);
      s = seed;
    }
    material_seed_ = material_seed;
  }
  return octave_seeds_;
}

double AlbedoSampler::albedo(const Material& material, const Vec3& p, const Vec3& n,
                             double footprint) {
  const auto [s, t] = triplanar_coordinates(p, n);
  const auto& seeds = octave_seeds(material.seed);
  const double inverse_footprint = 1.0 / std::max(footprint, 1e-6);
  double sum = 0.0;
  for (std::size_t k = 0; k < kSmoothOctaveCount; ++k) {
    const Octave& o = kSmoothOctaves[k];
    if (const double visible = visibility(o.wavelength, inverse_footprint); visible > 0.0) {
      const double x = s * o.frequency, y = t * o.frequency;
      const LatticeSquare& square = cached(squares_[k], x, y, seeds[k], lattice_square);
      sum += visible * o.weight * (interpolate(square, x, y) - 0.5);
    }
  }
  for (std::size_t k = 0; k < kCellOctaveCount; ++k) {
    const Octave& o = kCellOctaves[k];
    if (const double visible = visibility(o.wavelength, inverse_footprint); visible > 0.0) {
      const double x = s * o.frequency, y = t * o.frequency;
      const CellNeighbourhood& cells =
          cached(neighbourhoods_[k], x, y, seeds[kSmoothOctaveCount + k], cell_neighbourhood);
      sum += visible * o.weight * (nearest_value(cells, x, y) - 0.5);
    }
  }
  // sum/total is within ±0.5 and mostly within ±0.15: stretch it to the material's contrast.
  const double texture = tanh_from_exp(4.0 * sum / total_weight());
  return std::clamp(material.albedo * (1.0 + material.contrast * texture), 0.02, 1.0);
}

}  // namespace ekfslam::sim
