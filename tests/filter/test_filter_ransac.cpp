// 3-point RANSAC inside the EKF (SPEC §4.C) and the high-innovation inliers (§4.E) on a
// synthetic step: features initialized at a first pose, a noisy motion prediction, then
// observations at the true second pose with 1 px noise and injected wrong associations.

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "ekfslam/core/quaternion.hpp"
#include "ekfslam/filter/filter_ransac.hpp"
#include "ekfslam/filter/state_operations.hpp"
#include "filter_fixtures.hpp"

namespace ekfslam::filter {
namespace {

constexpr double kSigmaT = 0.02;   // motion noise, m
constexpr double kSigmaQ = 0.005;  // motion noise on each quaternion component

struct Scene {
  camera::PinholeCamera camera = test::sr4000_camera();
  core::Pose T_true;  // the true current pose
  EkfState prior;     // after the prediction
  std::vector<IndividuallyCompatibleMatch> matches;
  std::vector<bool> outlier;  // per match
};

struct Noise {
  double pixel_px = 1.0;       // observation noise (the filter assumes σ = 1 px)
  double feature_scale = 1.0;  // feature noise: 1 px lateral, 1 cm + 0.5 % depth, times this
};

/// m landmarks 1–6 m in front of the first pose; `outliers` of the visible ones are moved to a
/// random pixel ≥ 15 px from their true one. The same seed gives the same scene up to the
/// outlier injection.
Scene make_scene(std::uint64_t seed, std::size_t m, std::size_t outliers, const Noise& n = {}) {
  core::RandomSource rng(seed);
  Scene scene;
  const core::Pose T0{Vec3(0.2, -0.1, 0.3),
                      core::quat_from_rotation_vector(Vec3(0.05, -0.3, 0.02))};
  EkfState state = make_initial_state(T0, 1e-6 * Mat7::Identity());
  std::vector<Vec3> landmarks;
  std::vector<NewFeature> features;
  for (std::size_t i = 0; i < m; ++i) {
    const Vec3 p_cam = test::random_point_in_view(rng);
    landmarks.push_back(T0.transform(p_cam));
    const double sigma_lateral = n.feature_scale * p_cam.z() / 220.0;  // ~1 px
    const double sigma_depth = n.feature_scale * (0.01 + 0.005 * p_cam.z());
    const Vec3 sigma(sigma_lateral, sigma_lateral, sigma_depth);
    const Vec3 noise(rng.normal(0.0, sigma.x()), rng.normal(0.0, sigma.y()),
                     rng.normal(0.0, sigma.z()));
    features.push_back(NewFeature{p_cam + noise, Mat3(sigma.cwiseProduct(sigma).asDiagonal()), i});
  }
  add_features(state, features);

  const core::Pose T01{Vec3(0.05, 0.01, 0.15),
                       core::quat_from_rotation_vector(Vec3(0.01, 0.04, -0.005))};
  scene.T_true = core::compose(T0, T01);
  core::Pose u = T01;
  u.t += rng.normal_vec3(kSigmaT);
  u.q = (u.q + Vec4(rng.normal(), rng.normal(), rng.normal(), rng.normal()) * kSigmaQ).normalized();
  Mat7 Q = Mat7::Zero();
  Q.diagonal() << Vec3::Constant(kSigmaT * kSigmaT), Vec4::Constant(kSigmaQ * kSigmaQ);
  EXPECT_TRUE(predict(state, u, Q));
  scene.prior = state;

  const core::Pose T_cam_world = core::inverse(scene.T_true);
  for (std::size_t i = 0; i < m; ++i) {
    const std::optional<Vec2> pixel = scene.camera.project(T_cam_world.transform(landmarks[i]));
    const std::optional<PredictedObservation> p =
        predict_observation(state, i, scene.camera, UpdateConfig{});
    const Vec2 noise = n.pixel_px * Vec2(rng.normal(), rng.normal());
    if (!pixel || !p || !scene.camera.in_image(*pixel) || !scene.camera.in_image(p->pixel)) {
      continue;
    }
    IndividuallyCompatibleMatch match;
    match.feature = i;
    match.keypoint = scene.matches.size();
    match.pixel = *pixel + noise;
    match.prior = *p;
    scene.matches.push_back(match);
  }
  scene.outlier.assign(scene.matches.size(), false);
  for (std::size_t placed = 0; placed < std::min(outliers, scene.matches.size());) {
    const std::size_t j = rng.uniform_index(scene.matches.size());
    if (scene.outlier[j]) {
      continue;
    }
    const Vec2 wrong(rng.uniform(0.0, 175.0), rng.uniform(0.0, 143.0));
    if ((wrong - scene.matches[j].pixel).norm() < 15.0) {
      continue;
    }
    scene.matches[j].pixel = wrong;
    scene.outlier[j] = true;
    ++placed;
  }
  for (IndividuallyCompatibleMatch& match : scene.matches) {
    match.prior_nis = normalized_innovation_squared(match.pixel - match.prior.pixel, match.prior.S);
  }
  return scene;
}

struct Outcome {
  FilterRansacResult ransac;
  std::vector<std::size_t> hii;
  double translation_error = 0.0;  // m
  double rotation_error = 0.0;     // rad
  double nees = 0.0;               // pose NEES after both updates
};

double translation_error(const EkfState& s, const Scene& scene) {
  return (s.T_world_cam().t - scene.T_true.t).norm();
}

/// (x̂ − x)ᵀ P⁺ (x̂ − x) over the pose block, P⁺ the pseudo-inverse (q's radial direction is
/// null after the renormalization): ~χ²₆ for a consistent filter.
double pose_nees(const EkfState& s, const Scene& scene) {
  Quat q = scene.T_true.q;
  if (q.dot(s.T_world_cam().q) < 0.0) {
    q = -q;
  }
  Vec7 e;
  e << s.T_world_cam().t - scene.T_true.t, s.T_world_cam().q - q;
  const Eigen::SelfAdjointEigenSolver<Mat7> eig(s.P.topLeftCorner<kPoseSize, kPoseSize>());
  double nees = 0.0;
  for (int i = 0; i < kPoseSize; ++i) {
    if (eig.eigenvalues()(i) > 1e-12) {
      const double c = eig.eigenvectors().col(i).dot(e);
      nees += c * c / eig.eigenvalues()(i);
    }
  }
  return nees;
}

/// n_hyp for an inlier ratio, as SPEC §4.C.
double required_hypotheses(double inlier_ratio) {
  return std::ceil(std::log(0.01) / std::log(1.0 - std::pow(inlier_ratio, 3)));
}

/// Stages C, D and E of SPEC §4.
Outcome run_stages(const Scene& scene, std::uint64_t seed, const FilterRansacConfig& config = {}) {
  core::RandomSource rng(seed);
  Outcome out;
  out.ransac = find_low_innovation_inliers(scene.prior, scene.matches, scene.camera, config,
                                           UpdateConfig{}, rng);
  EkfState state = scene.prior;
  std::vector<Observation> observations;
  to_observations(scene.matches, out.ransac.low_innovation_inliers, observations);
  EXPECT_TRUE(update(state, observations, scene.camera, UpdateConfig{}).ok());
  out.hii = find_high_innovation_inliers(state, scene.matches, out.ransac.low_innovation_inliers,
                                         scene.camera, config, UpdateConfig{});
  to_observations(scene.matches, out.hii, observations);
  EXPECT_TRUE(update(state, observations, scene.camera, UpdateConfig{}).ok());
  out.translation_error = translation_error(state, scene);
  out.rotation_error = core::rotation_angle_between(state.T_world_cam().q, scene.T_true.q);
  out.nees = pose_nees(state, scene);
  return out;
}

TEST(FilterRansac, ThirtyPercentOutliersAreRejectedAndThePoseErrorStaysBounded) {
  // Per seed: no outlier among the LIIs and HIIs, ≥ 90 % of the true inliers kept. Over the
  // seeds (the per-seed error is dominated by the weakly observable translation/rotation
  // coupling of a 44° field of view, σ_t ≈ 11 mm after the update): RMS error with 30 %
  // outliers ≤ 1.5 × the noise-only RMS + 2 mm / 1 mrad, and the mean pose NEES consistent.
  constexpr std::uint64_t kSeeds = 10;
  double clean_t = 0.0, dirty_t = 0.0, clean_r = 0.0, dirty_r = 0.0, dirty_nees = 0.0;
  for (std::uint64_t seed = 1; seed <= kSeeds; ++seed) {
    const Scene clean = make_scene(seed, 60, 0);
    const Scene dirty = make_scene(seed, 60, 18);
    ASSERT_GE(clean.matches.size(), 55u);
    const Outcome c = run_stages(clean, 100 + seed);
    const Outcome d = run_stages(dirty, 100 + seed);
    std::size_t inliers_kept = 0;
    for (const std::vector<std::size_t>* set : {&d.ransac.low_innovation_inliers, &d.hii}) {
      for (const std::size_t j : *set) {
        EXPECT_FALSE(dirty.outlier[j]) << "seed " << seed << " ICM " << j;
        ++inliers_kept;
      }
    }
    EXPECT_GE(inliers_kept, (dirty.matches.size() - 18) * 9 / 10) << seed;
    EXPECT_GE(c.ransac.low_innovation_inliers.size() + c.hii.size(), clean.matches.size() * 9 / 10);
    clean_t += c.translation_error * c.translation_error;
    dirty_t += d.translation_error * d.translation_error;
    clean_r += c.rotation_error * c.rotation_error;
    dirty_r += d.rotation_error * d.rotation_error;
    dirty_nees += d.nees;
  }
  clean_t = std::sqrt(clean_t / kSeeds);
  dirty_t = std::sqrt(dirty_t / kSeeds);
  clean_r = std::sqrt(clean_r / kSeeds);
  dirty_r = std::sqrt(dirty_r / kSeeds);
  EXPECT_LE(dirty_t, 1.5 * clean_t + 2e-3) << "RMS translation clean " << clean_t;
  EXPECT_LE(dirty_r, 1.5 * clean_r + 1e-3) << "RMS rotation clean " << clean_r;
  EXPECT_LT(dirty_nees / kSeeds, 10.0);  // χ²₆: mean 6; 10 runs put 99.9 % below ~9.5
  RecordProperty("rms_translation_mm_clean", std::to_string(clean_t * 1e3));
  RecordProperty("rms_translation_mm_outliers", std::to_string(dirty_t * 1e3));
  RecordProperty("rms_rotation_mrad_clean", std::to_string(clean_r * 1e3));
  RecordProperty("rms_rotation_mrad_outliers", std::to_string(dirty_r * 1e3));
}

TEST(FilterRansac, HypothesisCountAdaptsToTheInlierRatio) {
  FilterRansacConfig config;
  config.max_hypotheses = 300;
  const Noise low{0.2, 0.1};
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    const Outcome precise = run_stages(make_scene(seed, 60, 0, low), seed, config);
    const Outcome clean = run_stages(make_scene(seed, 60, 0), seed, config);
    const Scene dirty_scene = make_scene(seed, 60, 18);
    const Outcome dirty = run_stages(dirty_scene, seed, config);
    const Scene all_wrong = make_scene(seed, 60, 60);
    core::RandomSource rng(seed);
    const FilterRansacResult noise = find_low_innovation_inliers(
        all_wrong.prior, all_wrong.matches, all_wrong.camera, config, UpdateConfig{}, rng);
    // Nearly every ICM supports the first hypothesis when the noise is well below τ.
    EXPECT_LE(precise.ransac.hypotheses, 3u) << seed;
    EXPECT_LT(precise.ransac.hypotheses, clean.ransac.hypotheses) << seed;
    EXPECT_LT(clean.ransac.hypotheses, dirty.ransac.hypotheses) << seed;
    const double ratio = static_cast<double>(dirty.ransac.low_innovation_inliers.size()) /
                         static_cast<double>(dirty_scene.matches.size());
    EXPECT_GE(static_cast<double>(dirty.ransac.hypotheses), required_hypotheses(ratio)) << seed;
    EXPECT_EQ(noise.hypotheses, config.max_hypotheses) << seed;
    EXPECT_EQ(clean.ransac.failed_hypotheses, 0u);
  }
}

TEST(FilterRansac, SameSeedSameResult) {
  const Scene scene = make_scene(11, 60, 18);
  const Outcome a = run_stages(scene, 5);
  const Outcome b = run_stages(scene, 5);
  EXPECT_EQ(a.ransac.low_innovation_inliers, b.ransac.low_innovation_inliers);
  EXPECT_EQ(a.ransac.hypotheses, b.ransac.hypotheses);
  EXPECT_EQ(a.hii, b.hii);
  EXPECT_EQ(a.translation_error, b.translation_error);
}

TEST(FilterRansac, FewerThanThreeMatchesSkipsRansacAndLeavesThemToTheHiiTest) {
  const Scene scene = make_scene(3, 60, 0);
  for (const std::size_t count : {0u, 1u, 2u}) {
    const std::vector<IndividuallyCompatibleMatch> few(scene.matches.begin(),
                                                       scene.matches.begin() + count);
    core::RandomSource rng(1);
    const FilterRansacResult r =
        find_low_innovation_inliers(scene.prior, few, scene.camera, {}, UpdateConfig{}, rng);
    EXPECT_TRUE(r.low_innovation_inliers.empty());
    EXPECT_EQ(r.hypotheses, 0u);
    std::vector<std::size_t> expected;
    for (std::size_t j = 0; j < count; ++j) {
      if (few[j].prior_nis < 9.2103) {
        expected.push_back(j);
      }
    }
    EXPECT_EQ(find_high_innovation_inliers(scene.prior, few, r.low_innovation_inliers, scene.camera,
                                           {}, UpdateConfig{}),
              expected);
  }
}

TEST(FilterRansac, HighInnovationInliersAreTheGatedComplementOfTheLowOnes) {
  const Scene scene = make_scene(4, 60, 18);
  core::RandomSource rng(9);
  const FilterRansacResult r =
      find_low_innovation_inliers(scene.prior, scene.matches, scene.camera, {}, {}, rng);
  EkfState state = scene.prior;
  std::vector<Observation> observations;
  to_observations(scene.matches, r.low_innovation_inliers, observations);
  ASSERT_TRUE(update(state, observations, scene.camera, {}).ok());
  FilterRansacConfig civera;
  civera.hii_gate_probability = 0.95;
  for (const FilterRansacConfig& config : {FilterRansacConfig{}, civera}) {
    const double gate = config.hii_gate_probability == 0.95 ? 5.9915 : 9.2103;
    const std::vector<std::size_t> hii = find_high_innovation_inliers(
        state, scene.matches, r.low_innovation_inliers, scene.camera, config, {});
    for (std::size_t j = 0; j < scene.matches.size(); ++j) {
      const bool is_lii =
          std::binary_search(r.low_innovation_inliers.begin(), r.low_innovation_inliers.end(), j);
      const bool is_hii = std::binary_search(hii.begin(), hii.end(), j);
      const PredictedObservation p =
          *predict_observation(state, scene.matches[j].feature, scene.camera, {});
      const double nis = normalized_innovation_squared(scene.matches[j].pixel - p.pixel, p.S);
      EXPECT_FALSE(is_lii && is_hii) << j;
      if (!is_lii && std::abs(nis - gate) > 1e-3) {
        EXPECT_EQ(is_hii, nis < gate) << j << " nis " << nis;
      }
    }
  }
  const std::vector<std::size_t> bad{scene.matches.size()};
  EXPECT_THROW(find_high_innovation_inliers(state, scene.matches, bad, scene.camera, {}, {}),
               std::invalid_argument);
}

TEST(FilterRansac, UnprojectableMatchesFailTheirHypothesesAndAreNeverInliers) {
  Scene scene = make_scene(5, 60, 0);
  // Ten more features behind the camera, with ICMs pointing at some pixel.
  std::vector<NewFeature> behind(10, NewFeature{Vec3(0.0, 0.0, -2.0), 1e-4 * Mat3::Identity(), 0});
  const std::size_t first = scene.prior.feature_count();
  add_features(scene.prior, behind);
  for (std::size_t i = 0; i < behind.size(); ++i) {
    IndividuallyCompatibleMatch match = scene.matches[i];
    match.feature = first + i;
    scene.matches.push_back(match);
  }
  core::RandomSource rng(2);
  const FilterRansacResult r =
      find_low_innovation_inliers(scene.prior, scene.matches, scene.camera, {}, {}, rng);
  EXPECT_GE(r.low_innovation_inliers.size(), 30u);
  for (const std::size_t j : r.low_innovation_inliers) {
    EXPECT_LT(scene.matches[j].feature, first);
  }
  // Every hypothesis drawing one of them fails (~38 % of them): some did, not all.
  EXPECT_GT(r.failed_hypotheses, 0u);
  EXPECT_LT(r.failed_hypotheses, r.hypotheses);
}

TEST(FilterRansac, RejectsBadConfigurationAndIndices) {
  const Scene scene = make_scene(6, 20, 0);
  core::RandomSource rng(1);
  FilterRansacConfig bad;
  bad.confidence = 1.0;
  EXPECT_THROW(find_low_innovation_inliers(scene.prior, scene.matches, scene.camera, bad, {}, rng),
               std::invalid_argument);
  bad = FilterRansacConfig{};
  bad.inlier_threshold_px = 0.0;
  EXPECT_THROW(find_low_innovation_inliers(scene.prior, scene.matches, scene.camera, bad, {}, rng),
               std::invalid_argument);
  std::vector<IndividuallyCompatibleMatch> wrong = scene.matches;
  wrong[0].feature = scene.prior.feature_count();
  EXPECT_THROW(find_low_innovation_inliers(scene.prior, wrong, scene.camera, {}, {}, rng),
               std::invalid_argument);
  std::vector<Observation> out;
  const std::vector<std::size_t> index{scene.matches.size()};
  EXPECT_THROW(to_observations(scene.matches, index, out), std::invalid_argument);
}

}  // namespace
}  // namespace ekfslam::filter
