#include "ekfslam/sim/terrain.hpp"

#include <cmath>

#include "ekfslam/sim/albedo_texture.hpp"

namespace ekfslam::sim {

double Terrain::elevation(double x, double z) const {
  double e = 0.0;
  for (const NoiseOctave& o : octaves_) {
    e += o.amplitude_m * 2.0 * (value_noise(x / o.wavelength_m, z / o.wavelength_m, o.seed) - 0.5);
  }
  for (const Bump& b : bumps_) {
    const double c = std::cos(b.angle_rad), s = std::sin(b.angle_rad);
    const double along = c * (x - b.x) + s * (z - b.z);
    const double across = -s * (x - b.x) + c * (z - b.z);
    const double q = along * along / (b.sigma_along_m * b.sigma_along_m) +
                     across * across / (b.sigma_across_m * b.sigma_across_m);
    if (q < 25.0) {
      e += b.height_m * std::exp(-0.5 * q);
    }
  }
  return e;
}

Vec3 Terrain::up_normal(double x, double z) const {
  constexpr double h = 0.01;
  const double de_dx = (elevation(x + h, z) - elevation(x - h, z)) / (2.0 * h);
  const double de_dz = (elevation(x, z + h) - elevation(x, z - h)) / (2.0 * h);
  // Surface y = −e(x, z): tangents (1, −de_dx, 0) and (0, −de_dz, 1); up is their cross
  // product oriented to negative y.
  return Vec3(-de_dx, -1.0, -de_dz).normalized();
}

}  // namespace ekfslam::sim
