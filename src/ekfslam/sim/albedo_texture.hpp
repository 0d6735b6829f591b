#pragma once
// Procedural albedo textures with detail at several scales (smooth value noise from 1 m down
// to 3 cm, and sharp-edged cell mosaics of 20, 8 and 3.5 cm), so that SIFT finds and re-finds
// features on simulated surfaces as on real ones. The texture is a pure function of the surface
// point: stable under camera motion.

#include <array>
#include <cstdint>
#include <optional>

#include "ekfslam/core/types.hpp"

namespace ekfslam::sim {

struct Material {
  double albedo = 0.5;    ///< mean albedo
  double contrast = 0.6;  ///< relative amplitude of the texture around the mean
  std::uint64_t seed = 0;
  /// The texture is laid in the world shifted by this: the albedo at p is that of the
  /// texture at p − texture_origin. Two copies of a surface, one moved by d, look the same
  /// when the copy's material has texture_origin += d (sim/twin_rooms.hpp). Zero: the
  /// texture's own frame is the world's (subtracting 0 is exact, the same values).
  Vec3 texture_origin = Vec3::Zero();
};

/// Albedo in [0.02, 1] at surface point `p` with normal `n` (triplanar: the texture lies in
/// the coordinate plane most facing the normal; at p − material.texture_origin). `footprint` [m] is
/// the width of the patch one pixel sees: octaves finer than ~2 footprints fade out, as the pixel
/// integrates them (no aliasing shimmer between frames).
double albedo(const Material& material, const Vec3& p, const Vec3& n, double footprint);

/// Value noise in [0, 1] on the unit lattice, C1-smooth, deterministic in `seed`.
double value_noise(double x, double y, std::uint64_t seed);

/// Cellular mosaic in [0, 1): the random value of the nearest of the jittered lattice
/// points (one per unit cell), so sharp-edged patches of about unit size.
double cell_noise(double x, double y, std::uint64_t seed);

/// albedo() for the pixels of a frame: remembers, per octave, the lattice cells it hashed
/// last. Neighbouring pixels mostly fall in the same cells, so a frame hashes each cell about
/// once instead of once per pixel. The octaves are evaluated side by side, two to an SSE2
/// register, and the mosaics' nine distances without branches. Gives exactly albedo()'s
/// values.
class AlbedoSampler {
 public:
  static constexpr std::size_t kSmoothOctaveCount = 6;  ///< value-noise octaves, 1 m … 3 cm
  static constexpr std::size_t kCellOctaveCount = 3;    ///< mosaic octaves, 20 … 3.5 cm
  /// The 9 jittered points of a mosaic neighbourhood, padded to whole registers.
  static constexpr std::size_t kNeighbourSlots = 10;

  double albedo(const Material& material, const Vec3& p, const Vec3& n, double footprint) {
    return albedo_of_octave_sum(material, octave_sum(material, p, n, footprint));
  }
  /// albedo() in its two steps, for loops over pixels that finish them in a loop of their own
  /// (whose exp and divisions then overlap from pixel to pixel): the octaves' weighted sum,
  /// and the albedo it gives.
  double octave_sum(const Material& material, const Vec3& p, const Vec3& n, double footprint);
  static double albedo_of_octave_sum(const Material& material, double sum);

  /// What was hashed last, per octave, as structures of arrays (one octave per SIMD lane).
  /// Cells are kept as the doubles ⌊x⌋, ⌊y⌋; NaN: nothing hashed (so after the first
  /// octave_seeds() call, which sets them so).
  struct Cache {
    /// Value noise: octave k's unit square [i, i+1] × [j, j+1] and its corner values at
    /// (i, j), (i+1, j), (i, j+1), (i+1, j+1).
    alignas(16) std::array<double, kSmoothOctaveCount> i, j, a, b, c, d;
    /// Mosaics: octave k's centre cell, and the jittered points of the 3×3 cells around it
    /// with their values (slot 9 a far-away dummy point).
    std::array<double, kCellOctaveCount> ci, cj;
    alignas(16) std::array<std::array<double, kNeighbourSlots>, kCellOctaveCount> x, y, value;
  };

 private:
  using OctaveSeeds = std::array<std::uint64_t, kSmoothOctaveCount + kCellOctaveCount>;
  /// The seed of every octave of the material with seed `material_seed`; when it changes,
  /// forgets the cells hashed for the previous material.
  const OctaveSeeds& octave_seeds(std::uint64_t material_seed);

  void forget_cells();

  std::optional<std::uint64_t> material_seed_;
  OctaveSeeds octave_seeds_{};
  Cache cache_{};
};

}  // namespace ekfslam::sim
