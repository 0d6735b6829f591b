#include "ekfslam/frontend/rigid_ransac.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <span>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "ekfslam/core/quaternion.hpp"
#include "ekfslam/core/random.hpp"

namespace ekfslam::frontend {
namespace {

// A measured value for the test report (--gtest_output=xml).
std::string format(double value) {
  std::ostringstream out;
  out.precision(3);
  out << value;
  return out.str();
}

// Synthetic correspondences seen by a depth camera: points 1–5 m deep inside a ±0.5·z by
// ±0.4·z frustum, dst = T(src) + isotropic noise, and a given number of outliers whose dst
// is uniform in the box [−2.5, 2.5] × [−2, 2] × [1, 5] m, unrelated to src.
struct Scene {
  core::Pose T_dst_src;
  std::vector<Vec3> src;
  std::vector<Vec3> dst;
  std::vector<bool> is_inlier;
};

Vec3 random_point_in_frustum(core::RandomSource& rng) {
  const double z = rng.uniform(1.0, 5.0);
  return Vec3(rng.uniform(-0.5, 0.5) * z, rng.uniform(-0.4, 0.4) * z, z);
}

Vec3 random_point_in_box(core::RandomSource& rng) {
  return Vec3(rng.uniform(-2.5, 2.5), rng.uniform(-2.0, 2.0), rng.uniform(1.0, 5.0));
}

Scene make_scene(core::RandomSource& rng, std::size_t n, std::size_t n_outliers, double noise_m) {
  Scene s;
  s.T_dst_src.q = core::quat_from_rotation_vector(rng.normal_vec3(0.1));
  s.T_dst_src.t = rng.normal_vec3(0.2);
  // Outliers at n_outliers random distinct indices (partial Fisher–Yates).
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), std::size_t{0});
  for (std::size_t k = 0; k < n_outliers; ++k) {
    std::swap(order[k], order[k + rng.uniform_index(n - k)]);
  }
  s.is_inlier.assign(n, true);
  for (std::size_t k = 0; k < n_outliers; ++k) {
    s.is_inlier[order[k]] = false;
  }
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3 p = random_point_in_frustum(rng);
    s.src.push_back(p);
    s.dst.push_back(s.is_inlier[i] ? Vec3(s.T_dst_src.transform(p) + rng.normal_vec3(noise_m))
                                   : random_point_in_box(rng));
  }
  return s;
}

TEST(RigidRansac, RecoversAKnownTransformWithHalfOutliers) {
  // 200 pairs, 50 % outliers, 5 mm noise per axis. The refit uses ~100 inliers: rotation error
  // ≈ σ / (√N · spread) ≈ 5 mm / (10 · 1.3 m) ≈ 0.4 mrad per axis; translation (at the origin,
  // ~3 m from the centroid) ≈ σ/√N + 3 m · 0.4 mrad ≈ 1.3 mm. The bounds (2 mrad, 5 mm) are
  // ~4σ of those, and well below what a single 3-point hypothesis achieves (~5 mrad), so they
  // also check that the least-squares refit happened.
  constexpr double kMaxRotationErrorRad = 2e-3;
  constexpr double kMaxTranslationErrorM = 5e-3;
  const RansacConfig config;  // SPEC defaults: 3 cm + 1 % depth, 99 %, ≤ 1000, ≥ 8
  double worst_rotation = 0.0;
  double worst_translation = 0.0;
  double worst_precision = 1.0;
  double worst_recall = 1.0;
  std::size_t most_iterations = 0;
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    core::RandomSource scene_rng(100 + seed);
    const Scene s = make_scene(scene_rng, 200, 100, 0.005);
    core::RandomSource rng(seed);
    const RansacResult r = ransac_rigid_transform(s.src, s.dst, config, rng);
    ASSERT_EQ(r.status, RansacStatus::ok) << "seed " << seed;
    ASSERT_TRUE(r.ok());

    const double rot_err = core::rotation_angle_between(r.T_dst_src.q, s.T_dst_src.q);
    const double trans_err = (r.T_dst_src.t - s.T_dst_src.t).norm();
    EXPECT_LT(rot_err, kMaxRotationErrorRad) << "seed " << seed;
    EXPECT_LT(trans_err, kMaxTranslationErrorM) << "seed " << seed;

    std::size_t true_positives = 0;
    for (const std::size_t i : r.inliers) {
      ASSERT_LT(i, s.src.size());
      true_positives += s.is_inlier[i] ? 1 : 0;
    }
    EXPECT_TRUE(std::is_sorted(r.inliers.begin(), r.inliers.end()));
    const double precision =
        static_cast<double>(true_positives) / static_cast<double>(r.inliers.size());
    const double recall = static_cast<double>(true_positives) / 100.0;
    // Noise residuals (~9 mm rms) sit far inside the 4–8 cm threshold: recall ~1; an outlier
    // lands within ~6 cm of its true image with probability ~1e-5: precision ~1.
    EXPECT_GE(precision, 0.99) << "seed " << seed;
    EXPECT_GE(recall, 0.98) << "seed " << seed;
    // rms of a 3-D residual with 5 mm per axis: √3 · 5 mm ≈ 8.7 mm.
    EXPECT_GT(r.inlier_rms_m, 0.006);
    EXPECT_LT(r.inlier_rms_m, 0.012);
    // Adaptive count: ε ≈ 0.5 needs log(0.01)/log(1 − 0.125) ≈ 35 hypotheses, not 1000.
    EXPECT_LT(r.iterations, 150u) << "seed " << seed;

    worst_rotation = std::max(worst_rotation, rot_err);
    worst_translation = std::max(worst_translation, trans_err);
    worst_precision = std::min(worst_precision, precision);
    worst_recall = std::min(worst_recall, recall);
    most_iterations = std::max(most_iterations, r.iterations);
  }
  RecordProperty("worst_rotation_error_rad", format(worst_rotation));
  RecordProperty("worst_translation_error_m", format(worst_translation));
  RecordProperty("worst_precision", format(worst_precision));
  RecordProperty("worst_recall", format(worst_recall));
  RecordProperty("most_iterations", std::to_string(most_iterations));
}

TEST(RigidRansac, WithoutOutliersStopsAfterAFewHypotheses) {
  core::RandomSource scene_rng(7);
  const Scene s = make_scene(scene_rng, 100, 0, 0.002);
  core::RandomSource rng(8);
  const RansacResult r = ransac_rigid_transform(s.src, s.dst, RansacConfig{}, rng);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r.inliers.size(), 100u);
  EXPECT_LE(r.iterations, 5u);  // ε ≈ 1 after the first hypothesis: N = log(0.01)/log(1 − ε³)
}

TEST(RigidRansac, PureOutliersAreAFailureAfterTheIterationCap) {
  core::RandomSource scene_rng(11);
  std::vector<Vec3> src;
  std::vector<Vec3> dst;
  for (int i = 0; i < 200; ++i) {
    src.push_back(random_point_in_frustum(scene_rng));
    dst.push_back(random_point_in_box(scene_rng));
  }
  const RansacConfig config;
  core::RandomSource rng(12);
  const RansacResult r = ransac_rigid_transform(src, dst, config, rng);
  EXPECT_EQ(r.status, RansacStatus::too_few_inliers);
  EXPECT_FALSE(r.ok());
  EXPECT_LT(r.inliers.size(), config.min_inliers);
  // The support stays ~3/200, so the adaptive count never drops below the cap.
  EXPECT_EQ(r.iterations, config.max_iterations);
}

TEST(RigidRansac, TooFewCorrespondences) {
  core::RandomSource scene_rng(13);
  const Scene s = make_scene(scene_rng, 10, 0, 0.0);
  const RansacConfig config;  // min_inliers = 8
  for (const std::size_t n : {0u, 1u, 2u, 7u}) {
    core::RandomSource rng(14);
    const RansacResult r =
        ransac_rigid_transform(std::span(s.src).first(n), std::span(s.dst).first(n), config, rng);
    EXPECT_EQ(r.status, RansacStatus::too_few_correspondences) << "n = " << n;
    EXPECT_EQ(r.iterations, 0u);
  }
  // Three exact pairs are enough once min_inliers allows it.
  RansacConfig three = config;
  three.min_inliers = 3;
  core::RandomSource rng(15);
  const RansacResult r =
      ransac_rigid_transform(std::span(s.src).first(3), std::span(s.dst).first(3), three, rng);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r.inliers, (std::vector<std::size_t>{0, 1, 2}));
  EXPECT_LT((r.T_dst_src.t - s.T_dst_src.t).norm(), 1e-9);
  EXPECT_LT(r.inlier_rms_m, 1e-9);
}

TEST(RigidRansac, CollinearInputIsDegenerate) {
  std::vector<Vec3> src;
  std::vector<Vec3> dst;
  for (int i = 0; i < 20; ++i) {
    src.emplace_back(0.1 * i, 0.05 * i, 1.0 + 0.2 * i);
    dst.emplace_back(0.1 * i + 0.3, 0.05 * i, 1.0 + 0.2 * i);
  }
  RansacConfig config;
  config.max_iterations = 50;
  core::RandomSource rng(16);
  const RansacResult r = ransac_rigid_transform(src, dst, config, rng);
  EXPECT_EQ(r.status, RansacStatus::degenerate);
  EXPECT_EQ(r.iterations, 50u);
}

TEST(RigidRansac, SizeMismatchThrows) {
  const std::vector<Vec3> src(10, Vec3::Zero());
  const std::vector<Vec3> dst(9, Vec3::Zero());
  core::RandomSource rng(17);
  EXPECT_THROW(ransac_rigid_transform(src, dst, RansacConfig{}, rng), std::invalid_argument);
}

TEST(RigidRansac, SameSeedGivesTheSameResult) {
  core::RandomSource scene_rng(18);
  const Scene s = make_scene(scene_rng, 150, 60, 0.005);
  core::RandomSource rng_a(19);
  core::RandomSource rng_b(19);
  const RansacResult a = ransac_rigid_transform(s.src, s.dst, RansacConfig{}, rng_a);
  const RansacResult b = ransac_rigid_transform(s.src, s.dst, RansacConfig{}, rng_b);
  ASSERT_TRUE(a.ok());
  EXPECT_EQ(a.status, b.status);
  EXPECT_EQ(a.iterations, b.iterations);
  EXPECT_EQ(a.inliers, b.inliers);
  EXPECT_EQ(a.T_dst_src.t, b.T_dst_src.t);  // bit-identical
  EXPECT_EQ(a.T_dst_src.q, b.T_dst_src.q);
  EXPECT_EQ(a.inlier_rms_m, b.inlier_rms_m);
  // And the generators advanced identically.
  EXPECT_EQ(rng_a.engine()(), rng_b.engine()());
}

}  // namespace
}  // namespace ekfslam::frontend
