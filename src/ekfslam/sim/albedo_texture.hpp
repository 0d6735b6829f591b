#pragma once
// Procedural albedo textures with detail at several scales (smooth value noise from 1 m down
// to 3 cm, and sharp-edged cell mosaics of 20, 8 and 3.5 cm), so that SIFT finds and re-finds
// features on simulated surfaces as on real ones. The texture is a pure function of the surface
// point: stable under camera motion.

#include <cstdint>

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

}  // namespace ekfslam::sim
