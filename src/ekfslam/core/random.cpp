#include "ekfslam/core/random.hpp"

#include <stdexcept>

namespace ekfslam::core {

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
