#include "ekfslam/core/random.hpp"

#include <array>
#include <bit>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace ekfslam::core {
namespace {

/// The Ziggurat of Marsaglia & Tsang (2000) for f(x) = exp(−x²/2), x ≥ 0: 256 layers of equal
/// area v. Layer 0 is the rectangle [0, r] × [0, f(r)] plus the tail beyond r, sampled as a
/// rectangle of width x[0] = v / f(r); layer i ≥ 1 is [0, x[i]] × [f(x[i]), f(x[i+1])].
struct Ziggurat {
  static constexpr int kLayers = 256;
  static constexpr double kTailStart = 3.6541528853610088;  // r for 256 layers
  std::array<double, kLayers + 1> x{};
  std::array<double, kLayers + 1> f{};  // f(x[i])

  Ziggurat() {
    const auto density = [](double t) { return std::exp(-0.5 * t * t); };
    const double r = kTailStart;
    const double area =
        r * density(r) + std::sqrt(std::numbers::pi / 2.0) * std::erfc(r / std::sqrt(2.0));
    x[0] = area / density(r);
    x[1] = r;
    for (int i = 1; i + 1 < kLayers; ++i) {
      x[i + 1] = std::sqrt(-2.0 * std::log(area / x[i] + density(x[i])));
    }
    x[kLayers] = 0.0;  // the top layer closes at f = 1 (to 1e-14 with this r)
    for (int i = 0; i <= kLayers; ++i) {
      f[i] = density(x[i]);
    }
  }
};

const Ziggurat& ziggurat() {
  static const Ziggurat table;
  return table;
}

/// Uniform in [0, 1) from the top 53 bits of a 64-bit draw.
double unit_interval(std::uint64_t bits) {
  return static_cast<double>(bits >> 11) * (1.0 / 9007199254740992.0);
}

/// Marsaglia's tail sampler: x > r from the normal density's tail.
double normal_tail(std::mt19937_64& engine, double r) {
  while (true) {
    const double x = -std::log(1.0 - unit_interval(engine())) / r;
    const double y = -std::log(1.0 - unit_interval(engine()));
    if (2.0 * y >= x * x) {
      return r + x;
    }
  }
}

/// The rest of a standard normal draw whose first engine draw `bits` fell outside the layer's
/// part wholly under the curve (about 1 % of them): the tail, the wedge, or a new try (whose
/// draw may fall anywhere again; the first one repeats the inline test, to no other effect).
[[gnu::noinline]] double ziggurat_slow_path(std::mt19937_64& engine, std::uint64_t bits) {
  const Ziggurat& z = ziggurat();
  while (true) {
    const auto layer = static_cast<int>(bits & 0xFF);
    const double sign = (bits & 0x100) != 0 ? -1.0 : 1.0;
    const double x = unit_interval(bits) * z.x[layer];
    if (x < z.x[layer + 1]) {
      return sign * x;  // inside the layer's part that lies wholly under the curve
    }
    if (layer == 0) {
      return sign * normal_tail(engine, Ziggurat::kTailStart);
    }
    const double y = z.f[layer] + unit_interval(engine()) * (z.f[layer + 1] - z.f[layer]);
    if (y < std::exp(-0.5 * x * x)) {
      return sign * x;  // in the wedge, under the curve
    }
    bits = engine();
  }
}

/// One standard normal draw. The layer (bits 0–7), the sign (bit 8) and the abscissa (bits
/// 11–63) come from disjoint bits of one draw, so they are independent (Doornik 2005). The
/// common case inline, the rest in ziggurat_slow_path().
inline double ziggurat_standard_normal(const Ziggurat& z, std::mt19937_64& engine) {
  const std::uint64_t bits = engine();
  const auto layer = static_cast<int>(bits & 0xFF);
  const double x = unit_interval(bits) * z.x[layer];
  if (x < z.x[layer + 1]) [[likely]] {
    // Inside the layer's part wholly under the curve. The sign bit flipped by bit 8 without a
    // branch (which would mispredict every other draw): −x exactly where it is set.
    return std::bit_cast<double>(std::bit_cast<std::uint64_t>(x) ^ ((bits & 0x100) << 55));
  }
  return ziggurat_slow_path(engine, bits);
}

}  // namespace

double RandomSource::uniform() {
  return std::uniform_real_distribution<double>(0.0, 1.0)(engine_);
}

double RandomSource::uniform(double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(engine_);
}

std::size_t RandomSource::uniform_index(std::size_t n) {
  if (n == 0) {
    throw std::invalid_argument("RandomSource::uniform_index: n must be > 0");
  }
  return std::uniform_int_distribution<std::size_t>(0, n - 1)(engine_);
}

double RandomSource::normal(double mean, double stddev) {
  return std::normal_distribution<double>(mean, stddev)(engine_);
}

double RandomSource::ziggurat_normal(double mean, double stddev) {
  return mean + stddev * ziggurat_standard_normal(ziggurat(), engine_);
}

void RandomSource::ziggurat_normals(std::span<double> out) {
  const Ziggurat& z = ziggurat();
  for (double& x : out) {
    x = ziggurat_standard_normal(z, engine_);
  }
}

Vec3 RandomSource::normal_vec3(double stddev) {
  std::normal_distribution<double> n(0.0, stddev);
  const double x = n(engine_);
  const double y = n(engine_);
  const double z = n(engine_);
  return Vec3(x, y, z);
}

RandomSource RandomSource::split() {
  return RandomSource(engine_());
}

}  // namespace ekfslam::core
