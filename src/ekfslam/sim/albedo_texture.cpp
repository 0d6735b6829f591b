#include "ekfslam/sim/albedo_texture.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <limits>

#include "ekfslam/core/random.hpp"

namespace ekfslam::sim {
namespace {

using core::splitmix64;
using Cache = AlbedoSampler::Cache;

/// Two doubles, an SSE2 register (GCC/Clang vector extension: element-wise IEEE arithmetic,
/// the same roundings as the scalar code), and the result of comparing two of them (0 or −1).
using Lanes = double __attribute__((vector_size(16)));
using LaneMask = std::int64_t __attribute__((vector_size(16)));
constexpr std::size_t kLanes = 2;

Lanes load(const double* p) {
  Lanes v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
void store(double* p, Lanes v) {
  std::memcpy(p, &v, sizeof v);
}
Lanes broadcast(double x) {
  return Lanes{x, x};
}

/// The hash of lattice point (i, j).
std::uint64_t lattice_hash(std::int64_t i, std::int64_t j, std::uint64_t seed) {
  return splitmix64(seed ^ splitmix64(static_cast<std::uint64_t>(i) * 0x9E3779B97F4A7C15ULL +
                                      static_cast<std::uint64_t>(j) * 0xC2B2AE3D27D4EB4FULL));
}

/// Uniform in [0, 1) at lattice point (i, j).
double lattice(std::int64_t i, std::int64_t j, std::uint64_t seed) {
  return static_cast<double>(lattice_hash(i, j, seed) >> 11) * (1.0 / 9007199254740992.0);
}

/// The quintic fade of value noise, for a double or for Lanes.
template <class T>
T fade(T t) {
  return t * t * t * (t * (6.0 * t - 15.0) + 10.0);
}

/// Value noise inside a unit square from its corner values at (0, 0), (1, 0), (0, 1), (1, 1)
/// and the faded offsets (u, v) from its corner (0, 0); for doubles or Lanes.
template <class T>
T blend(T a, T b, T c, T d, T u, T v) {
  return (a + (b - a) * u) + ((c + (d - c) * u) - (a + (b - a) * u)) * v;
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

/// One field of every octave, as lanes; the padding lanes 0 (wavelength 0: never visible).
template <std::size_t Padded, std::size_t N>
constexpr std::array<double, Padded> lanes_of(const std::array<Octave, N>& octaves,
                                              double Octave::*field) {
  static_assert(Padded >= N && Padded % kLanes == 0);
  std::array<double, Padded> values{};
  for (std::size_t k = 0; k < N; ++k) {
    values[k] = octaves[k].*field;
  }
  return values;
}
constexpr std::size_t kSmoothPadded = AlbedoSampler::kSmoothOctaveCount;
constexpr std::size_t kCellPadded = AlbedoSampler::kCellOctaveCount + 1;
static_assert(kSmoothPadded % kLanes == 0 && kCellPadded % kLanes == 0);
alignas(16) constexpr auto kSmoothWavelengths = lanes_of<kSmoothPadded>(kSmoothOctaves,
                                                                        &Octave::wavelength);
alignas(16) constexpr auto kSmoothFrequencies = lanes_of<kSmoothPadded>(kSmoothOctaves,
                                                                        &Octave::frequency);
alignas(16) constexpr auto kSmoothWeights = lanes_of<kSmoothPadded>(kSmoothOctaves,
                                                                    &Octave::weight);
alignas(16) constexpr auto kCellWavelengths = lanes_of<kCellPadded>(kCellOctaves,
                                                                    &Octave::wavelength);
alignas(16) constexpr auto kCellFrequencies = lanes_of<kCellPadded>(kCellOctaves,
                                                                    &Octave::frequency);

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
Lanes visibility(Lanes wavelength, double inverse_footprint) {
  const Lanes v = (wavelength * inverse_footprint - 2.0) / 2.0;
  const Lanes at_least_0 = v < 0.0 ? Lanes{} : v;  // std::clamp(v, 0, 1)
  return 1.0 < at_least_0 ? broadcast(1.0) : at_least_0;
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

/// ⌊x⌋ of both lanes, exactly, without SSE4.1's roundpd: below 2⁵¹, adding and subtracting
/// 1.5 · 2⁵² rounds to an integer (to nearest), which is 1 too large where it rounded up;
/// from 2⁵¹ on, every double is an integer.
Lanes floor_lanes(Lanes x) {
  constexpr double kRound = 6755399441055744.0;  // 1.5 · 2⁵²
  const Lanes rounded = (x + kRound) - kRound;
  const Lanes floored = rounded > x ? rounded - 1.0 : rounded;
  const Lanes magnitude = x < 0.0 ? -x : x;
  return magnitude < 2251799813685248.0 ? floored : x;  // 2⁵¹
}

/// Octave `k`'s value-noise square with corner (fx, fy), hashed into `cache`.
void hash_square(Cache& cache, std::size_t k, double fx, double fy, std::uint64_t seed) {
  const auto i = static_cast<std::int64_t>(fx), j = static_cast<std::int64_t>(fy);
  cache.i[k] = fx;
  cache.j[k] = fy;
  cache.a[k] = lattice(i, j, seed);
  cache.b[k] = lattice(i + 1, j, seed);
  cache.c[k] = lattice(i, j + 1, seed);
  cache.d[k] = lattice(i + 1, j + 1, seed);
}

/// Mosaic octave `k`'s jittered points of the 3×3 cells around cell (fx, fy), and their
/// values, hashed into `cache`.
void hash_neighbourhood(Cache& cache, std::size_t k, double fx, double fy, std::uint64_t seed) {
  const auto i = static_cast<std::int64_t>(fx), j = static_cast<std::int64_t>(fy);
  cache.ci[k] = fx;
  cache.cj[k] = fy;
  std::size_t slot = 0;
  for (std::int64_t dj = -1; dj <= 1; ++dj) {
    for (std::int64_t di = -1; di <= 1; ++di, ++slot) {
      const std::uint64_t h = lattice_hash(i + di, j + dj, seed);
      // The cell's jittered centre from two 16-bit fields of the hash, its value from the top.
      cache.x[k][slot] = static_cast<double>(i + di) + static_cast<double>(h & 0xFFFF) / 65536.0;
      cache.y[k][slot] =
          static_cast<double>(j + dj) + static_cast<double>((h >> 16) & 0xFFFF) / 65536.0;
      cache.value[k][slot] = static_cast<double>(h >> 40) / 16777216.0;
    }
  }
  for (; slot < AlbedoSampler::kNeighbourSlots; ++slot) {
    cache.x[k][slot] = cache.y[k][slot] = 1e100;  // never the nearest
    cache.value[k][slot] = 0.0;
  }
}

/// The value of the point of (xs, ys) nearest to (x, y); of equally near ones the first, as a
/// scan with `<` finds it. Without branches (which point is nearest is unpredictable): the
/// squared distances two at a time, their minimum (exact in any order), then the first slot
/// at that minimum from a bit mask.
double nearest_value(const std::array<double, AlbedoSampler::kNeighbourSlots>& xs,
                     const std::array<double, AlbedoSampler::kNeighbourSlots>& ys,
                     const std::array<double, AlbedoSampler::kNeighbourSlots>& values, double x,
                     double y) {
  constexpr std::size_t kBlocks = AlbedoSampler::kNeighbourSlots / kLanes;
  std::array<Lanes, kBlocks> distance;
  Lanes nearest = broadcast(std::numeric_limits<double>::infinity());
  for (std::size_t b = 0; b < kBlocks; ++b) {
    const Lanes dx = load(&xs[kLanes * b]) - x, dy = load(&ys[kLanes * b]) - y;
    distance[b] = dx * dx + dy * dy;
    nearest = distance[b] < nearest ? distance[b] : nearest;
  }
  const double minimum = nearest[1] < nearest[0] ? nearest[1] : nearest[0];
  LaneMask slots{};  // bit k: slot k is at the minimum
  for (std::size_t b = 0; b < kBlocks; ++b) {
    const LaneMask bits{std::int64_t{1} << (kLanes * b), std::int64_t{2} << (kLanes * b)};
    slots |= (distance[b] == minimum) & bits;
  }
  // The dummy slot 9 (value 0) when nothing is: (x, y) NaN, as the scan found no point.
  const auto mask = static_cast<std::uint64_t>(slots[0] | slots[1]) | (1U << 9);
  return values[static_cast<std::size_t>(std::countr_zero(mask))];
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
  const std::int64_t i = floor_to_integer(x), j = floor_to_integer(y);
  return blend(lattice(i, j, seed), lattice(i + 1, j, seed), lattice(i, j + 1, seed),
               lattice(i + 1, j + 1, seed), fade(x - static_cast<double>(i)),
               fade(y - static_cast<double>(j)));
}

double cell_noise(double x, double y, std::uint64_t seed) {
  Cache cells;
  hash_neighbourhood(cells, 0, static_cast<double>(floor_to_integer(x)),
                     static_cast<double>(floor_to_integer(y)), seed);
  return nearest_value(cells.x[0], cells.y[0], cells.value[0], x, y);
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
    forget_cells();
  }
  return octave_seeds_;
}

void AlbedoSampler::forget_cells() {
  constexpr double kNothing = std::numeric_limits<double>::quiet_NaN();  // equals no cell
  cache_.i.fill(kNothing);
  cache_.j.fill(kNothing);
  cache_.ci.fill(kNothing);
  cache_.cj.fill(kNothing);
}

double AlbedoSampler::octave_sum(const Material& material, const Vec3& p, const Vec3& n,
                                 double footprint) {
  const auto [s, t] = triplanar_coordinates(p - material.texture_origin, n);
  const auto& seeds = octave_seeds(material.seed);
  const double inverse_footprint = 1.0 / std::max(footprint, 1e-6);
  Cache& c = cache_;
  // Every octave's term visible · weight · (noise − 0.5), 0 where it is not visible; added up
  // in albedo()'s order at the end.
  alignas(16) std::array<double, kSmoothOctaveCount + kCellOctaveCount + 1> terms{};

  // The value-noise octaves, two at a time.
  for (std::size_t k = 0; k < kSmoothOctaveCount; k += kLanes) {
    const Lanes visible = visibility(load(&kSmoothWavelengths[k]), inverse_footprint);
    const Lanes x = s * load(&kSmoothFrequencies[k]), y = t * load(&kSmoothFrequencies[k]);
    const Lanes fx = floor_lanes(x), fy = floor_lanes(y);
    const LaneMask stale = (visible > 0.0) & ((fx != load(&c.i[k])) | (fy != load(&c.j[k])));
    for (std::size_t l = 0; l < kLanes; ++l) {
      if (stale[l] != 0) {  // rare: the pixel left the octave's square
        hash_square(c, k + l, fx[l], fy[l], seeds[k + l]);
      }
    }
    const Lanes u = fade(x - load(&c.i[k])), v = fade(y - load(&c.j[k]));
    const Lanes a = load(&c.a[k]), b = load(&c.b[k]), cc = load(&c.c[k]), d = load(&c.d[k]);
    const Lanes noise = (a + (b - a) * u) + ((cc + (d - cc) * u) - (a + (b - a) * u)) * v;
    const Lanes term = visible * load(&kSmoothWeights[k]) * (noise - 0.5);
    store(&terms[k], visible > 0.0 ? term : Lanes{});
  }

  // The mosaics: their coordinates and cells two at a time, then each one's nearest point.
  alignas(16) std::array<double, kCellOctaveCount + 1> visible_cells{}, xs{}, ys{}, fxs{}, fys{};
  for (std::size_t k = 0; k < kCellOctaveCount; k += kLanes) {
    const Lanes x = s * load(&kCellFrequencies[k]), y = t * load(&kCellFrequencies[k]);
    store(&visible_cells[k], visibility(load(&kCellWavelengths[k]), inverse_footprint));
    store(&xs[k], x);
    store(&ys[k], y);
    store(&fxs[k], floor_lanes(x));
    store(&fys[k], floor_lanes(y));
  }
  for (std::size_t k = 0; k < kCellOctaveCount; ++k) {
    if (visible_cells[k] > 0.0) {
      if (fxs[k] != c.ci[k] || fys[k] != c.cj[k]) {  // rare: the pixel left the centre cell
        hash_neighbourhood(c, k, fxs[k], fys[k], seeds[kSmoothOctaveCount + k]);
      }
      const double value = nearest_value(c.x[k], c.y[k], c.value[k], xs[k], ys[k]);
      terms[kSmoothOctaveCount + k] = visible_cells[k] * kCellOctaves[k].weight * (value - 0.5);
    }
  }

  double sum = 0.0;
  for (std::size_t k = 0; k < kSmoothOctaveCount + kCellOctaveCount; ++k) {
    sum += terms[k];  // + 0 for the invisible octaves: changes no sum
  }
  return sum;
}

double AlbedoSampler::albedo_of_octave_sum(const Material& material, double sum) {
  // sum/total is within ±0.5 and mostly within ±0.15: stretch it to the material's contrast.
  const double texture = tanh_from_exp(4.0 * sum / total_weight());
  return std::clamp(material.albedo * (1.0 + material.contrast * texture), 0.02, 1.0);
}

}  // namespace ekfslam::sim
