#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <span>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "ekfslam/core/quaternion.hpp"
#include "ekfslam/core/random.hpp"
#include "ekfslam/core/rigid_fit.hpp"
#include "ekfslam/frontend/rigid_ransac.hpp"

namespace ekfslam::frontend {
namespace {

using Vec7 = Eigen::Matrix<double, 7, 1>;

// A measured value for the test report (--gtest_output=xml).
std::string format(double value) {
  std::ostringstream out;
  out.precision(3);
  out << value;
  return out.str();
}

// A fixed inlier geometry: n points 1–5 m deep in a camera frustum, and a pose change.
struct Geometry {
  core::Pose T_dst_src;
  std::vector<Vec3> src;
};

Geometry make_geometry(core::RandomSource& rng, std::size_t n, const Quat& q) {
  Geometry g;
  g.T_dst_src.q = q;
  g.T_dst_src.t = Vec3(0.1, -0.05, 0.2);
  for (std::size_t i = 0; i < n; ++i) {
    const double z = rng.uniform(1.0, 5.0);
    g.src.emplace_back(rng.uniform(-0.5, 0.5) * z, rng.uniform(-0.4, 0.4) * z, z);
  }
  return g;
}

std::vector<Vec3> noisy_dst(const Geometry& g, double noise_m, core::RandomSource& rng) {
  std::vector<Vec3> dst;
  dst.reserve(g.src.size());
  for (const Vec3& p : g.src) {
    dst.push_back(g.T_dst_src.transform(p) + rng.normal_vec3(noise_m));
  }
  return dst;
}

Quat generic_rotation() {
  return core::quat_from_rotation_vector(Vec3(0.05, -0.12, 0.08));
}

double translation_trace(const Mat7& C) {
  return C.block<3, 3>(0, 0).trace();
}
double rotation_trace(const Mat7& C) {
  return C.block<4, 4>(3, 3).trace();
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

TEST(BootstrapCovariance, AgreesWithMonteCarloCovarianceOfTheFit) {
  // 60 inliers (a typical VRO inlier set), 5 mm noise per axis on dst.
  constexpr std::size_t kPoints = 60;
  constexpr double kNoise = 0.005;
  core::RandomSource rng(31);
  const Geometry g = make_geometry(rng, kPoints, generic_rotation());

  // Monte-Carlo covariance of the estimate [t, q] over 300 independent noisy draws.
  constexpr int kDraws = 300;
  std::vector<Vec7> estimates;
  for (int k = 0; k < kDraws; ++k) {
    const std::vector<Vec3> dst = noisy_dst(g, kNoise, rng);
    const auto T = core::fit_rigid_transform(g.src, dst);
    ASSERT_TRUE(T.has_value());
    const Quat q = T->q.dot(g.T_dst_src.q) < 0.0 ? Quat(-T->q) : T->q;
    Vec7 x;
    x << T->t, q;
    estimates.push_back(x);
  }
  Vec7 mean = Vec7::Zero();
  for (const Vec7& x : estimates) {
    mean += x;
  }
  mean /= kDraws;
  Mat7 C_mc = Mat7::Zero();
  for (const Vec7& x : estimates) {
    C_mc += (x - mean) * (x - mean).transpose();
  }
  C_mc /= kDraws - 1;

  // Bootstrap (100 resamples, no floor so only the resampling is compared) of 7 single
  // draws; the median damps the draw-to-draw spread. Standard errors: MC variance with 300
  // draws ≈ 8 %, bootstrap with 100 resamples ≈ 15 %, plus the bootstrap's own bias at
  // n = 60 (a few %): the ratios of traces should lie well within [0.6, 1.6].
  BootstrapConfig config;
  config.translation_floor_m = 0.0;
  config.rotation_floor = 0.0;
  std::vector<double> ratio_t;
  std::vector<double> ratio_q;
  for (int k = 0; k < 7; ++k) {
    const std::vector<Vec3> dst = noisy_dst(g, kNoise, rng);
    const auto T = core::fit_rigid_transform(g.src, dst);
    ASSERT_TRUE(T.has_value());
    const auto C = bootstrap_covariance(g.src, dst, *T, config, rng);
    ASSERT_TRUE(C.has_value());
    ratio_t.push_back(translation_trace(*C) / translation_trace(C_mc));
    ratio_q.push_back(rotation_trace(*C) / rotation_trace(C_mc));
  }
  const double median_t = median(ratio_t);
  const double median_q = median(ratio_q);
  EXPECT_GT(median_t, 0.6);
  EXPECT_LT(median_t, 1.6);
  EXPECT_GT(median_q, 0.6);
  EXPECT_LT(median_q, 1.6);
  RecordProperty("median_translation_trace_ratio", format(median_t));
  RecordProperty("median_rotation_trace_ratio", format(median_q));
  RecordProperty("mc_translation_trace_m2", format(translation_trace(C_mc)));
  RecordProperty("mc_rotation_trace", format(rotation_trace(C_mc)));
}

TEST(BootstrapCovariance, IsSymmetricPositiveDefiniteWithTheFloor) {
  core::RandomSource rng(32);
  const Geometry g = make_geometry(rng, 40, generic_rotation());
  const std::vector<Vec3> dst = noisy_dst(g, 0.005, rng);
  const auto T = core::fit_rigid_transform(g.src, dst);
  ASSERT_TRUE(T.has_value());
  const BootstrapConfig config;
  const auto C = bootstrap_covariance(g.src, dst, *T, config, rng);
  ASSERT_TRUE(C.has_value());
  EXPECT_TRUE(C->allFinite());
  EXPECT_EQ(*C, C->transpose());
  EXPECT_EQ(Eigen::LLT<Mat7>(*C).info(), Eigen::Success);
  const Eigen::SelfAdjointEigenSolver<Mat7> eig(*C);
  // The smallest eigenvalue is at least the smallest floor² (the Δq block alone has rank 3).
  EXPECT_GE(eig.eigenvalues().minCoeff(), 0.99 * config.rotation_floor * config.rotation_floor);
  for (int k = 0; k < 3; ++k) {
    EXPECT_GE((*C)(k, k), config.translation_floor_m * config.translation_floor_m);
  }
  for (int k = 3; k < 7; ++k) {
    EXPECT_GE((*C)(k, k), config.rotation_floor * config.rotation_floor);
  }
}

TEST(BootstrapCovariance, NoiseFreeDataGivesExactlyTheFloor) {
  core::RandomSource rng(33);
  const Geometry g = make_geometry(rng, 30, generic_rotation());
  const std::vector<Vec3> dst = noisy_dst(g, 0.0, rng);
  BootstrapConfig config;
  config.translation_floor_m = 2e-3;
  config.rotation_floor = 3e-4;
  const auto C = bootstrap_covariance(g.src, dst, g.T_dst_src, config, rng);
  ASSERT_TRUE(C.has_value());
  Vec7 floor_sq;
  floor_sq << Vec3::Constant(4e-6), Vec4::Constant(9e-8);
  EXPECT_LT((*C - Mat7(floor_sq.asDiagonal())).cwiseAbs().maxCoeff(), 1e-15);
}

TEST(BootstrapCovariance, QuaternionSignsAreKeptInTheEstimatesHemisphere) {
  // A half turn has w = 0: the fits return w ≥ 0, so their vector part flips sign from one
  // resample to the next. Without the hemisphere flip the Δq block would be of order 1.
  core::RandomSource rng(34);
  const Quat half_turn = core::quat_from_rotation_vector(std::numbers::pi * Vec3(0, 0.6, 0.8));
  const Geometry g_half = make_geometry(rng, 50, half_turn);
  Geometry g_generic = g_half;
  g_generic.T_dst_src.q = generic_rotation();
  const std::vector<Vec3> noise_rng_dst = noisy_dst(g_half, 0.005, rng);

  const BootstrapConfig config;
  core::RandomSource rng_a(35);
  const auto C_half =
      bootstrap_covariance(g_half.src, noise_rng_dst, g_half.T_dst_src, config, rng_a);
  ASSERT_TRUE(C_half.has_value());
  EXPECT_LT(rotation_trace(*C_half), 1e-4);

  // The same with −q as the estimate: every sample lands in the other hemisphere, so the
  // covariance is that of [t, −q]: S C S with S = diag(1, 1, 1, −1, −1, −1, −1).
  core::Pose negated = g_half.T_dst_src;
  negated.q = -negated.q;
  core::RandomSource rng_b(35);
  const auto C_neg = bootstrap_covariance(g_half.src, noise_rng_dst, negated, config, rng_b);
  ASSERT_TRUE(C_neg.has_value());
  Vec7 signs;
  signs << 1, 1, 1, -1, -1, -1, -1;
  const Mat7 C_expected = signs.asDiagonal() * (*C_half) * signs.asDiagonal();
  EXPECT_LT((*C_neg - C_expected).cwiseAbs().maxCoeff(), 1e-15);

  // And comparable to a generic rotation with the same points and noise (rotation spread
  // does not depend on the rotation itself).
  std::vector<Vec3> generic_dst;
  for (std::size_t i = 0; i < g_half.src.size(); ++i) {
    const Vec3 noise = noise_rng_dst[i] - g_half.T_dst_src.transform(g_half.src[i]);
    generic_dst.push_back(g_generic.T_dst_src.transform(g_generic.src[i]) + noise);
  }
  core::RandomSource rng_c(35);
  const auto C_generic =
      bootstrap_covariance(g_generic.src, generic_dst, g_generic.T_dst_src, config, rng_c);
  ASSERT_TRUE(C_generic.has_value());
  const double ratio = rotation_trace(*C_half) / rotation_trace(*C_generic);
  EXPECT_GT(ratio, 0.3);
  EXPECT_LT(ratio, 3.0);
}

TEST(BootstrapCovariance, DegenerateInputGivesNullopt) {
  const BootstrapConfig config;
  core::RandomSource rng(36);
  // Collinear points: every resample fails.
  std::vector<Vec3> src;
  std::vector<Vec3> dst;
  for (int i = 0; i < 20; ++i) {
    src.emplace_back(0.1 * i, 0.0, 1.0 + 0.2 * i);
    dst.emplace_back(0.1 * i + 0.3, 0.0, 1.0 + 0.2 * i);
  }
  EXPECT_FALSE(bootstrap_covariance(src, dst, core::Pose{}, config, rng).has_value());
  // Fewer than three pairs.
  const Geometry g = make_geometry(rng, 4, generic_rotation());
  const std::vector<Vec3> g_dst = noisy_dst(g, 0.001, rng);
  EXPECT_FALSE(bootstrap_covariance(std::span(g.src).first(2), std::span(g_dst).first(2),
                                    g.T_dst_src, config, rng)
                   .has_value());
  // Three pairs: a resample has three distinct pairs with probability 6/27 < ½.
  EXPECT_FALSE(bootstrap_covariance(std::span(g.src).first(3), std::span(g_dst).first(3),
                                    g.T_dst_src, config, rng)
                   .has_value());
  // Four pairs: ≥ 3 distinct with probability 168/256 > ½.
  EXPECT_TRUE(bootstrap_covariance(g.src, g_dst, g.T_dst_src, config, rng).has_value());
  // Mismatched sizes are a caller bug.
  EXPECT_THROW(bootstrap_covariance(std::span(g.src).first(4), std::span(g_dst).first(3),
                                    g.T_dst_src, config, rng),
               std::invalid_argument);
}

}  // namespace
}  // namespace ekfslam::frontend
