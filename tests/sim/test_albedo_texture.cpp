// The procedural albedo texture: its values pinned, value ranges, and the frame sampler's
// caching giving exactly the values of a fresh evaluation.

#include "ekfslam/sim/albedo_texture.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>

namespace ekfslam::sim {
namespace {

const std::array<Vec3, 3> kNormals = {Vec3(0, -1, 0), Vec3(0, 0.3, -1).normalized(),
                                      Vec3(1, 0.2, 0.1).normalized()};
constexpr std::array<double, 4> kFootprints = {0.004, 0.012, 0.03, 0.2};

TEST(AlbedoTexture, ValuesArePinned) {
  // Computed by the texture of commit 3f6e5ab (one lattice hash per cell and pixel, divisions
  // by the wavelengths, std::tanh): the worlds' textures stay as they were to rounding, and
  // the terrain's value noise exactly.
  const Material m{0.45, 0.6, 0x1234567ULL};
  constexpr std::array<double, 12> kExpected = {
      0.24855173657882509, 0.36144004128180157, 0.42722245958975769, 0.43562059036577944,
      0.50156159243538267, 0.51527498538388783, 0.49195009225193465, 0.51742203378244167,
      0.36199501810487,    0.46941895990867555, 0.37358344705120133, 0.40536899091739603};
  for (int k = 0; k < 12; ++k) {
    const Vec3 p(-2.3 + 0.731 * k, 0.17 * k - 0.9, 1.05 + 0.377 * k);
    EXPECT_NEAR(albedo(m, p, kNormals[k % 3], kFootprints[k % 4]), kExpected[k], 1e-14) << k;
  }
  EXPECT_DOUBLE_EQ(value_noise(3.7, -12.2, 99), 0.70401088038119419);
  EXPECT_DOUBLE_EQ(cell_noise(3.7, -12.2, 99), 0.18032103776931763);
}

TEST(AlbedoTexture, ValuesStayInTheirRanges) {
  const Material m{0.9, 1.0, 5};  // bright and contrasty: the clamps are reached
  for (int k = 0; k < 20000; ++k) {
    const double x = 0.0137 * k - 40.0, y = 0.0291 * k - 300.0;
    const double v = value_noise(x, y, 3), c = cell_noise(x, y, 3);
    ASSERT_GE(v, 0.0);
    ASSERT_LE(v, 1.0);
    ASSERT_GE(c, 0.0);
    ASSERT_LT(c, 1.0);
    const double a = albedo(m, Vec3(x, y, 0.5 * x), kNormals[k % 3], kFootprints[k % 4]);
    ASSERT_GE(a, 0.02);
    ASSERT_LE(a, 1.0);
  }
}

TEST(AlbedoSampler, GivesExactlyTheValuesOfAFreshEvaluation) {
  // Scan lines across two materials, each of the three texture planes and changing
  // footprints, as a frame's pixels go: the cached cells must never leak into a wrong octave,
  // material or cell.
  const std::array<Material, 2> materials = {Material{0.5, 0.6, 11}, Material{0.3, 0.4, 12}};
  AlbedoSampler sampler;
  for (int row = 0; row < 40; ++row) {
    for (int col = 0; col < 176; ++col) {
      const Vec3 p(0.004 * col - 0.3, 0.9 - 0.006 * row, 1.0 + 0.002 * col);
      const Material& m = materials[(col / 30) % 2];
      const Vec3& n = kNormals[(col / 50 + row) % 3];
      const double footprint = 0.002 + 0.0004 * ((col + 7 * row) % 100);
      ASSERT_EQ(sampler.albedo(m, p, n, footprint), albedo(m, p, n, footprint))
          << row << "," << col;
    }
  }
}

TEST(AlbedoTexture, DetailFinerThanTheFootprintFadesOut) {
  // With a 40 cm footprint every octave but the 1 m one is gone: points 1 mm apart agree to
  // the smooth octave's slope, while at 4 mm footprints the 3.5 cm mosaic's edges show.
  const Material m{0.5, 0.6, 21};
  double coarse_jump = 0.0, fine_jump = 0.0;
  for (int k = 0; k < 2000; ++k) {
    const Vec3 p(0.001 * k, 0.0, 0.37), q(0.001 * (k + 1), 0.0, 0.37);
    coarse_jump = std::max(
        coarse_jump, std::abs(albedo(m, p, kNormals[0], 0.4) - albedo(m, q, kNormals[0], 0.4)));
    fine_jump = std::max(
        fine_jump, std::abs(albedo(m, p, kNormals[0], 0.004) - albedo(m, q, kNormals[0], 0.004)));
  }
  EXPECT_LT(coarse_jump, 0.01);
  EXPECT_GT(fine_jump, 0.02);
}

}  // namespace
}  // namespace ekfslam::sim
