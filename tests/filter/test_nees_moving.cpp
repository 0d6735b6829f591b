// Monte-Carlo consistency of the filter with a moving camera (the feature-level simulation:
// known world points, perfect association, Gaussian pixel noise, pose changes with a known Q).
//
// An SR4000-like camera (176×144, fx 220, no distortion) orbits ~3.5 m in front of a fixed
// set of world points 2–5 m ahead, ~3 cm and ~0.5° per step with a small vertical and
// pitch/roll wobble. In every run:
//  - step 0: the prior pose is the truth perturbed by a draw from P_0|0; every point visible
//    at the true pose is initialized by add_features() from a noisy back-projection (pixel
//    ± N(0, σ_px²), radial range ± N(0, σ_range²)) with the covariance of
//    camera_point_from_pixel(), the same model the noise was drawn from;
//  - steps 1…20: u_meas = u_true ⊕ (δr, δθ), i.e. Δr + δr and Δq ⊗ exp(δθ) with δr, δθ
//    isotropic Gaussian, and the filter is told Q = J diag(σ_r², σ_θ²) Jᵀ + floor, J the 7×6
//    Jacobian of that map at u_meas (test::pose_covariance); predict; every point visible at
//    the true pose is observed at its true projection + N(0, σ_px² I) with perfect
//    association; the prior NIS of each observation is recorded; update.
// The pose NEES is taken in the 6 minimal coordinates (test::pose_nees) and averaged over the
// runs at every step.

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <numbers>
#include <optional>
#include <span>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "ekfslam/camera/point_noise.hpp"
#include "ekfslam/core/chi_square.hpp"
#include "ekfslam/eval/pose_nees.hpp"
#include "ekfslam/filter/covariance_health.hpp"
#include "ekfslam/filter/ekf_update.hpp"
#include "ekfslam/filter/observation_model.hpp"
#include "ekfslam/filter/state_operations.hpp"
#include "filter_fixtures.hpp"

namespace ekfslam::filter {
namespace {

constexpr int kRuns = 50;
constexpr int kSteps = 20;
constexpr std::size_t kLandmarks = 42;
constexpr double kDegree = std::numbers::pi / 180.0;
constexpr double kOrbitRadius = 3.5;           // m, ~3 cm of arc per step
constexpr double kOrbitStep = 0.5 * kDegree;   // rad of yaw per step
constexpr double kSigmaPriorPosition = 0.005;  // m, P_0|0
constexpr double kSigmaPriorAngle = 0.003;     // rad, P_0|0
constexpr double kSigmaDeltaPosition = 0.005;  // m per step, Q
constexpr double kSigmaDeltaAngle = 0.003;     // rad per step, Q
constexpr double kQFloor = 1e-12;              // added to Q's diagonal
constexpr double kRangeSigmaBase = 0.01;       // m, σ_range = base + ratio · range
constexpr double kRangeSigmaRatio = 0.005;
constexpr double kSigmaPixel = 1.0;              // px, observations and initialization
constexpr std::uint64_t kConsistentSeed = 7100;  // run r uses kConsistentSeed + r
constexpr std::uint64_t kOverconfidentSeed = 7200;

/// The true trajectory T_world_cam(k), k = 0…kSteps, and the world points.
struct MovingScene {
  camera::PinholeCamera camera = test::sr4000_camera(/*distorted=*/false);
  std::vector<core::Pose> truth;
  std::vector<Vec3> landmarks;
};

MovingScene make_scene() {
  MovingScene scene;
  // An arbitrary base frame, so that the world axes are not the camera's.
  const core::Pose T_world_base{Vec3(0.4, -0.3, 1.2),
                                core::quat_from_rotation_vector(Vec3(0.15, -0.6, 0.05))};
  const Vec3 centre(0.0, 0.0, kOrbitRadius);  // in the base frame
  for (int k = 0; k <= kSteps; ++k) {
    const double yaw = (k - kSteps / 2) * kOrbitStep;  // −5° … +5°, base origin at k = 10
    const Quat q_yaw = core::quat_from_rotation_vector(Vec3(0.0, yaw, 0.0));
    core::Pose T_base_cam;
    T_base_cam.t = centre + core::rotate(q_yaw, Vec3(0.0, 0.0, -kOrbitRadius)) +
                   Vec3(0.0, 0.04 * std::sin(0.35 * k), 0.0);
    T_base_cam.q =
        core::quat_multiply(q_yaw, core::quat_from_rotation_vector(Vec3(
                                       0.01 * std::sin(0.3 * k), 0.0, 0.01 * std::cos(0.2 * k))));
    scene.truth.push_back(core::compose(T_world_base, T_base_cam));
  }
  // Points in the frustum of the middle pose (the base frame), 2–5 m deep, away from the
  // image border so that most stay in view along the orbit.
  core::RandomSource rng(7001);
  for (std::size_t i = 0; i < kLandmarks; ++i) {
    const double z = rng.uniform(2.0, 5.0);
    const Vec3 p_base(rng.uniform(-0.4, 0.4) * z, rng.uniform(-0.3, 0.3) * z, z);
    scene.landmarks.push_back(T_world_base.transform(p_base));
  }
  return scene;
}

const MovingScene& scene() {
  static const MovingScene s = make_scene();
  return s;
}

/// The true pixel of a world point from a true pose, when it lies in the image.
std::optional<Vec2> true_pixel(const camera::PinholeCamera& camera, const core::Pose& T_world_cam,
                               const Vec3& p_world) {
  const std::optional<Vec2> pixel = camera.project(core::inverse(T_world_cam).transform(p_world));
  if (!pixel || !camera.in_image(*pixel)) {
    return std::nullopt;
  }
  return pixel;
}

Vec2 pixel_noise(core::RandomSource& rng) {
  return {rng.normal(0.0, kSigmaPixel), rng.normal(0.0, kSigmaPixel)};
}

/// The joint NIS of one step's stacked observations at the prior, νᵀ S⁻¹ ν with
/// S = H P Hᵀ + σ² I (2k × 2k, H by blocks). For a consistent filter it is χ²(2k) and,
/// the innovation sequence being white, independent across steps — which the
/// per-observation NIS of one step are not (they share the pose and map errors).
double stacked_nis(const EkfState& state, std::span<const Observation> observations,
                   const camera::PinholeCamera& camera, double sigma_pixel) {
  const std::size_t k = observations.size();
  const Eigen::Index k2 = 2 * static_cast<Eigen::Index>(k);
  std::vector<Mat27> H_pose(k);
  std::vector<Mat23> H_feature(k);
  VecX innovation(k2);
  for (std::size_t j = 0; j < k; ++j) {
    const std::optional<Vec2> h =
        observe_feature(camera, state.T_world_cam(), state.p_world_feature(observations[j].feature),
                        &H_pose[j], &H_feature[j]);
    if (!h) {
      return std::numeric_limits<double>::infinity();
    }
    innovation.segment<2>(2 * static_cast<Eigen::Index>(j)) = observations[j].pixel - *h;
  }
  const MatX& P = state.P;
  MatX PHt(state.dimension(), k2);
  for (std::size_t j = 0; j < k; ++j) {
    PHt.middleCols<2>(2 * static_cast<Eigen::Index>(j)).noalias() =
        P.leftCols<kPoseSize>() * H_pose[j].transpose() +
        P.middleCols<kFeatureSize>(feature_offset(observations[j].feature)) *
            H_feature[j].transpose();
  }
  MatX S(k2, k2);
  for (std::size_t j = 0; j < k; ++j) {
    S.middleRows<2>(2 * static_cast<Eigen::Index>(j)).noalias() =
        H_pose[j] * PHt.topRows<kPoseSize>() +
        H_feature[j] * PHt.middleRows<kFeatureSize>(feature_offset(observations[j].feature));
  }
  S.diagonal().array() += sigma_pixel * sigma_pixel;
  const Eigen::LLT<MatX> llt(S);
  if (llt.info() != Eigen::Success) {
    return std::numeric_limits<double>::infinity();
  }
  return innovation.dot(llt.solve(innovation));
}

struct MovingResult {
  std::array<double, kSteps> anees_predicted{};  ///< after predict, averaged over the runs
  std::array<double, kSteps> anees_updated{};    ///< after update
  double nis_sum = 0.0;              ///< Σ of the per-observation prior NIS (predict_observation)
  double stacked_nis_sum = 0.0;      ///< Σ over the steps of the stacked prior NIS
  std::size_t nis_samples = 0;       ///< 2-D observations (= Σ of the stacked NIS's k)
  std::vector<double> run_mean_nis;  ///< per run: mean of its per-observation NIS
  std::size_t features_initialized = 0;  ///< summed over the runs
  std::size_t failures = 0;              ///< predict/update/covariance checks that failed
  double mean_nis() const { return nis_sum / static_cast<double>(nis_samples); }
  double mean_stacked_nis() const { return stacked_nis_sum / static_cast<double>(nis_samples); }
};

/// kRuns seeded runs; the filter is told Q · told_q_scale (the truth is drawn with Q).
MovingResult simulate(double told_q_scale, std::uint64_t seed) {
  const MovingScene& s = scene();
  const camera::PinholeCamera& camera = s.camera;
  const camera::PointNoiseConfig point_noise{kSigmaPixel, kRangeSigmaBase, kRangeSigmaRatio};
  const UpdateConfig config{kSigmaPixel};

  MovingResult result;
  for (int run = 0; run < kRuns; ++run) {
    core::RandomSource rng(seed + static_cast<std::uint64_t>(run));

    // Step 0: the prior pose and the map, from the true pose's view.
    const core::Pose prior = test::perturb_pose(s.truth[0], rng.normal_vec3(kSigmaPriorPosition),
                                                rng.normal_vec3(kSigmaPriorAngle));
    EkfState state = make_initial_state(
        prior, test::pose_covariance(prior.q, kSigmaPriorPosition, kSigmaPriorAngle));
    std::vector<NewFeature> new_features;
    for (std::size_t j = 0; j < s.landmarks.size(); ++j) {
      const Vec3 p_cam = core::inverse(s.truth[0]).transform(s.landmarks[j]);
      const std::optional<Vec2> pixel = true_pixel(camera, s.truth[0], s.landmarks[j]);
      if (!pixel) {
        continue;
      }
      const double range = p_cam.norm();
      const std::optional<camera::CameraPoint> point = camera::camera_point_from_pixel(
          camera, *pixel + pixel_noise(rng),
          range + rng.normal(0.0, camera::range_sigma_m(range, point_noise)),
          camera::RangeType::radial, point_noise);
      if (!point) {
        ++result.failures;
        continue;
      }
      new_features.push_back({point->p_cam, point->covariance, j});  // descriptor_ref = j
    }
    add_features(state, new_features);
    result.features_initialized += state.feature_count();

    std::vector<Observation> observations;
    double run_nis_sum = 0.0;
    std::size_t run_nis_samples = 0;
    for (int k = 1; k <= kSteps; ++k) {
      const core::Pose u_true = core::compose(core::inverse(s.truth[k - 1]), s.truth[k]);
      const core::Pose u_meas = test::perturb_pose(u_true, rng.normal_vec3(kSigmaDeltaPosition),
                                                   rng.normal_vec3(kSigmaDeltaAngle));
      Mat7 Q = test::pose_covariance(u_meas.q, kSigmaDeltaPosition, kSigmaDeltaAngle);
      Q.diagonal().array() += kQFloor;
      if (!predict(state, u_meas, told_q_scale * Q)) {
        ++result.failures;
      }
      result.anees_predicted[k - 1] += test::pose_nees(state, s.truth[k]);

      observations.clear();
      for (std::size_t i = 0; i < state.feature_count(); ++i) {
        const Vec3& p_world = s.landmarks[state.features[i].descriptor_ref];
        const std::optional<Vec2> pixel = true_pixel(camera, s.truth[k], p_world);
        if (!pixel) {
          continue;
        }
        const Vec2 z = *pixel + pixel_noise(rng);
        const std::optional<PredictedObservation> predicted =
            predict_observation(state, i, camera, config);
        if (!predicted) {
          ++result.failures;
          continue;
        }
        run_nis_sum += normalized_innovation_squared(z - predicted->pixel, predicted->S);
        ++run_nis_samples;
        observations.push_back({i, z});
      }
      result.stacked_nis_sum += stacked_nis(state, observations, camera, kSigmaPixel);
      if (!update(state, observations, camera, config).ok()) {
        ++result.failures;
      }
      result.anees_updated[k - 1] += test::pose_nees(state, s.truth[k]);
    }
    if (!check_covariance(state).ok()) {  // once per run: it costs as much as an update
      ++result.failures;
    }
    result.nis_sum += run_nis_sum;
    result.nis_samples += run_nis_samples;
    result.run_mean_nis.push_back(run_nis_sum / static_cast<double>(run_nis_samples));
  }
  for (int k = 0; k < kSteps; ++k) {
    result.anees_predicted[k] /= kRuns;
    result.anees_updated[k] /= kRuns;
  }
  return result;
}

const MovingResult& consistent_result() {
  static const MovingResult r = simulate(1.0, kConsistentSeed);
  return r;
}

std::string join(std::span<const double> values) {
  std::ostringstream out;
  for (const double v : values) {
    out << v << ' ';
  }
  return out.str();
}

TEST(MovingCameraConsistency, SceneKeepsMostPointsInViewForTwentySteps) {
  const MovingScene& s = scene();
  std::size_t in_view_at_start = 0;
  std::size_t in_view_throughout = 0;
  for (const Vec3& p : s.landmarks) {
    bool always = true;
    for (const core::Pose& T : s.truth) {
      always = always && true_pixel(s.camera, T, p).has_value();
    }
    in_view_at_start += true_pixel(s.camera, s.truth[0], p).has_value() ? 1 : 0;
    in_view_throughout += always ? 1 : 0;
  }
  RecordProperty("in_view_at_start", static_cast<int>(in_view_at_start));
  RecordProperty("in_view_throughout", static_cast<int>(in_view_throughout));
  EXPECT_GE(in_view_at_start, 40u);
  EXPECT_GE(10 * in_view_throughout, 9 * in_view_at_start);  // most stay in view
  for (int k = 1; k <= kSteps; ++k) {
    const core::Pose u = core::compose(core::inverse(s.truth[k - 1]), s.truth[k]);
    EXPECT_GT(u.t.norm(), 0.02);
    EXPECT_LT(u.t.norm(), 0.04);
    EXPECT_GT(core::rotation_vector(u.q).norm(), 0.3 * kDegree);
    EXPECT_LT(core::rotation_vector(u.q).norm(), 0.8 * kDegree);
  }
}

// The posterior pose NEES, averaged over the runs, inside the two-sided 95 % bounds of the
// average of kRuns χ²(6) at every one of the 20 steps. These are 20 correlated 95 % tests
// (a run's initial pose error is unobservable and its map errors persist, so its NEES moves
// little from step to step): even a consistent filter has some step outside them for a
// sizeable fraction of seed sets — measured for this scene, 11 of 40 independent sets of
// 50 runs, while 1000 runs give ANEES 5.85–6.09 at every step. A failure after a change
// that only shifts the random stream therefore calls for a many-run check before the filter
// is blamed. The prior (after predict) NEES is recorded, not asserted: its step-to-step
// scatter is larger (24 of 40 sets have a step outside).
TEST(MovingCameraConsistency, AveragePoseNeesStaysInsideItsChiSquareBoundsForTwentySteps) {
  const auto [lower, upper] = eval::average_chi_square_bounds(6.0, kRuns);
  const MovingResult& r = consistent_result();
  RecordProperty("anees_predicted", join(r.anees_predicted));
  RecordProperty("anees_updated", join(r.anees_updated));
  EXPECT_EQ(r.failures, 0u);
  for (int k = 0; k < kSteps; ++k) {
    EXPECT_GT(r.anees_updated[k], lower) << "step " << k + 1;
    EXPECT_LT(r.anees_updated[k], upper) << "step " << k + 1;
  }
}

// The per-observation prior NIS (predict_observation) has mean 2 for a consistent filter,
// but its samples are not independent: the observations of a step share the pose error and
// a feature keeps its map error over the steps, so [χ²_2N(0.025)/N, χ²_2N(0.975)/N] with N
// the sample count is too narrow (over 40 sets of 50 runs the mean's spread was 2.5× the
// independent-sample one, and 20 of the 40 fell outside). Its tolerance is therefore taken
// from the runs, which are independent: mean within 2 ± t₄₉(0.975) · SE with
// SE = sd(per-run means) / √kRuns. The stacked NIS of each step (χ²(2k), white over the
// steps) sums to a χ²(2N), for which the χ² bound is exact (2 of the 40 sets outside).
TEST(MovingCameraConsistency, AverageNisOfTheObservationsMatchesChiSquareTwo) {
  const MovingResult& r = consistent_result();
  const double n = static_cast<double>(r.nis_samples);
  const auto [lower, upper] = eval::average_chi_square_bounds(2.0, n);

  double run_mean = 0.0;
  for (const double m : r.run_mean_nis) {
    run_mean += m / kRuns;
  }
  double run_variance = 0.0;
  for (const double m : r.run_mean_nis) {
    run_variance += (m - run_mean) * (m - run_mean) / (kRuns - 1);
  }
  constexpr double kT49 = 2.0096;  // Student t, 49 dof, 0.975
  const double tolerance = kT49 * std::sqrt(run_variance / kRuns);

  RecordProperty("mean_nis", std::to_string(r.mean_nis()));
  RecordProperty("mean_nis_tolerance", std::to_string(tolerance));
  RecordProperty("mean_stacked_nis", std::to_string(r.mean_stacked_nis()));
  RecordProperty("nis_samples", static_cast<int>(r.nis_samples));
  RecordProperty("chi_square_bounds", std::to_string(lower) + " " + std::to_string(upper));
  EXPECT_NEAR(r.mean_nis(), 2.0, tolerance);
  EXPECT_GT(r.mean_stacked_nis(), lower);
  EXPECT_LT(r.mean_stacked_nis(), upper);
}

// A filter told Q/4 (σ of the pose change halved) is overconfident: its average NEES over
// the runs and steps lies above the upper bound (7.8–10.6 over 20 sets of 50 runs; single
// steps dipped to 6.7, so the steps are not asserted one by one), and so does its stacked
// NIS (2.15–2.19 against an upper bound of ~2.02).
TEST(MovingCameraConsistency, AFilterToldAQuarterOfQFailsTheNeesTest) {
  const double upper = eval::average_chi_square_bounds(6.0, kRuns).second;
  const MovingResult r = simulate(0.25, kOverconfidentSeed);
  RecordProperty("anees_updated", join(r.anees_updated));
  double mean = 0.0;
  for (const double v : r.anees_updated) {
    mean += v / kSteps;
  }
  RecordProperty("anees_updated_mean", std::to_string(mean));
  RecordProperty("mean_stacked_nis", std::to_string(r.mean_stacked_nis()));
  EXPECT_GT(mean, upper);
  EXPECT_GT(r.mean_stacked_nis(),
            eval::average_chi_square_bounds(2.0, static_cast<double>(r.nis_samples)).second);
}

}  // namespace
}  // namespace ekfslam::filter
