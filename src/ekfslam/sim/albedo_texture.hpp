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
};

/// Albedo in [0.02, 1] at surface point `p` with normal `n` (triplanar: the texture lies in
/// the coordinate plane most facing the normal). `footprint` [m] is the width of the patch
/// one pixel sees: octaves finer than ~2 footprints fade out, as the pixel integrates them
/// (no aliasing shimmer between frames).
double albedo(const Material& material, const Vec3& p, const Vec3& n, double footprint);

/// Value noise in [0, 1] on the unit lattice, C1-smooth, deterministic in `seed`.
double value_noise(double x, double y, std::uint64_t seed);

/// Cellular mosaic in [0, 1): the random value of the nearest of the jittered lattice
/// points (one per unit cell), so sharp-edged patches of about unit size.
double cell_noise(double x, double y, std::uint64_t seed);

/// albedo() for the pixels of a frame: remembers, per octave, the lattice cells it hashed
/// last. Neighbouring pixels mostly fall in the same cells, so a frame hashes each cell about
/// once instead of once per pixel. Gives exactly albedo()'s values.
class AlbedoSampler {
 public:
  static constexpr std::size_t kSmoothOctaveCount = 6;  ///< value-noise octaves, 1 m … 3 cm
  static constexpr std::size_t kCellOctaveCount = 3;    ///< mosaic octaves, 20 … 3.5 cm

  double albedo(const Material& material, const Vec3& p, const Vec3& n, double footprint);

  /// The lattice values at the corners of the unit square [i, i+1] × [j, j+1].
  struct LatticeSquare {
    std::int64_t i = 0, j = 0;
    std::uint64_t seed = 0;
    std::array<double, 4> corner{};  ///< at (i, j), (i+1, j), (i, j+1), (i+1, j+1)
  };
  /// The jittered points of the 3×3 cells around cell (i, j), and their mosaic values.
  struct CellNeighbourhood {
    std::int64_t i = 0, j = 0;
    std::uint64_t seed = 0;
    std::array<double, 9> x{}, y{}, value{};
  };

 private:
  using OctaveSeeds = std::array<std::uint64_t, kSmoothOctaveCount + kCellOctaveCount>;
  /// The seed of every octave of the material with seed `material_seed`.
  const OctaveSeeds& octave_seeds(std::uint64_t material_seed);

  std::optional<std::uint64_t> material_seed_;
  OctaveSeeds octave_seeds_{};
  std::array<std::optional<LatticeSquare>, kSmoothOctaveCount> squares_;
  std::array<std::optional<CellNeighbourhood>, kCellOctaveCount> neighbourhoods_;
};

}  // namespace ekfslam::sim
