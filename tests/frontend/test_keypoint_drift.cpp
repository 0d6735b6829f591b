// The keypoints' drift measured online (frontend/keypoint_drift.hpp): lag-1 against lag-2
// reprojection residuals of three-frame tracks, on a simulated sequence whose keypoints carry
// white noise σ_w and a random walk σ_d per step.

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "ekfslam/core/error.hpp"
#include "ekfslam/core/quaternion.hpp"
#include "ekfslam/core/random.hpp"
#include "ekfslam/frontend/keypoint_drift.hpp"
#include "feature_scenes.hpp"

namespace ekfslam::frontend {
namespace {

struct Sequence {
  std::vector<FrameFeatures> frames;
  std::vector<core::Pose> T_prev_cur;  ///< [k] the motion from frame k to frame k+1
  std::vector<Match> matches;          ///< keypoint i of one frame ↔ keypoint i of the next
};

/// `n` world points 1.5–4 m in front of a camera that turns and steps between `frames`
/// frames. Keypoint i of frame k is its point's projection plus a random walk (σ_d per step
/// and axis) plus white noise (σ_w); p_cam is back-projected from that pixel at the true
/// depth. A fraction `wrong` of the matches of each step point at the wrong keypoint. With
/// `sigma_shared` > 0 every keypoint also moves with a smooth field over the image that
/// random-walks by up to σ_shared per step and axis (the same for neighbouring keypoints).
Sequence sequence(std::size_t n, std::size_t frames, double sigma_w, double sigma_d, double wrong,
                  std::uint64_t seed, double sigma_shared = 0.0) {
  const camera::PinholeCamera camera(test::scene_intrinsics());
  core::RandomSource rng(seed);
  core::Pose step;
  step.t = Vec3(0.02, -0.005, 0.015);
  step.q = core::quat_from_rotation_vector(Vec3(0.004, 0.01, -0.005));
  std::vector<Vec3> points;  // in camera 0
  while (points.size() < n) {
    const Vec2 pixel(rng.uniform(60.0, 260.0), rng.uniform(50.0, 190.0));
    points.push_back(
        *camera.back_project(pixel, rng.uniform(1.5, 4.0), camera::RangeType::z_depth));
  }
  Sequence s;
  std::vector<Vec2> walk(n, Vec2::Zero());
  Vec2 shared = Vec2::Zero();  // the field's amplitudes
  constexpr double kWavelengthPx = 400.0;
  core::Pose T_0_k;  // camera k in camera 0
  for (std::size_t k = 0; k < frames; ++k) {
    FrameFeatures f;
    const core::Pose T_k_0 = core::inverse(T_0_k);
    for (std::size_t i = 0; i < n; ++i) {
      const Vec3 p = T_k_0.transform(points[i]);
      const std::optional<Vec2> seen = camera.project(p);
      Keypoint kp;
      const Vec2 field(shared.x() * std::sin(2.0 * M_PI * seen->x() / kWavelengthPx),
                       shared.y() * std::cos(2.0 * M_PI * seen->y() / kWavelengthPx));
      kp.pixel = *seen + walk[i] + field + Vec2(rng.normal(0.0, sigma_w), rng.normal(0.0, sigma_w));
      kp.p_cam = *camera.back_project(kp.pixel, p.z(), camera::RangeType::z_depth);
      kp.p_cam_covariance = Mat3::Identity() * 1e-4;
      f.keypoints.push_back(kp);
      walk[i] += Vec2(rng.normal(0.0, sigma_d), rng.normal(0.0, sigma_d));
    }
    if (sigma_shared > 0.0) {  // no draw otherwise: the other tests' sequences stay as they were
      shared += Vec2(rng.normal(0.0, sigma_shared), rng.normal(0.0, sigma_shared));
    }
    s.frames.push_back(f);
    s.T_prev_cur.push_back(step);
    T_0_k = core::compose(T_0_k, step);
  }
  for (std::size_t i = 0; i < n; ++i) {
    s.matches.push_back({i, i, 0.0});
  }
  if (wrong > 0.0) {  // the same wrong matches in every step
    for (Match& m : s.matches) {
      if (rng.uniform(0.0, 1.0) < wrong) {
        m.current = (m.current + 1 + static_cast<std::size_t>(rng.uniform(0.0, 30.0))) % n;
      }
    }
  }
  return s;
}

/// The drift of a sequence (above) and how it is measured.
struct Drift {
  double sigma_w = 0.3;
  double sigma_d = 0.0;
  double sigma_shared = 0.0;
  bool remove_shared = false;
};

/// σ_d estimated over 15 steps of 150 tracks (30 steps with `remove_shared`: 75 pairs each);
/// the motions handed to the estimator are off by a rotation of `motion_error` rad per axis
/// (VRO's error); `drift` adds the shared field and says how σ_d is measured.
double estimate(double sigma_w, double sigma_d, double wrong, std::uint64_t seed,
                double motion_error = 0.0, const Drift& drift = {}) {
  const camera::PinholeCamera camera(test::scene_intrinsics());
  KeypointDriftConfig config;
  config.enabled = true;
  config.remove_shared = drift.remove_shared;
  KeypointDriftEstimator estimator(config, 0.0);
  // A pair of tracks is one residual: twice the steps fill the window.
  const std::size_t frames = drift.remove_shared ? 31 : 16;
  const Sequence s = sequence(150, frames, sigma_w, sigma_d, wrong, seed, drift.sigma_shared);
  core::RandomSource rng(seed + 1000);
  for (std::size_t k = 1; k < s.frames.size(); ++k) {
    core::Pose T = s.T_prev_cur[k - 1];
    const Vec3 error(rng.normal(0.0, motion_error), rng.normal(0.0, motion_error),
                     rng.normal(0.0, motion_error));
    T.q = core::quat_multiply(T.q, core::quat_from_rotation_vector(error));
    estimator.add(s.frames[k - 1], s.frames[k], s.matches, T, camera);
  }
  // 14 steps of 150 tracks fill the window, but for the wrong matches the gate leaves out.
  EXPECT_GE(estimator.tracks(), wrong > 0.0 ? 1800u : 2000u);
  return estimator.sigma_px();
}

double estimate(const Drift& d, std::uint64_t seed) {
  return estimate(d.sigma_w, d.sigma_d, 0.0, seed, 0.0, d);
}

TEST(KeypointDriftEstimator, RecoversTheSimulatedDriftWhateverTheWhiteNoise) {
  // σ_d² is a difference of two variances of about 2σ_w² each, known to a few per cent over
  // the window, and the estimate is its lower confidence bound: 0.2 px is resolved next to
  // σ_w = 0.3 px; next to 1 px white noise reads as none, and 0.5 px as about half of it.
  EXPECT_LT(estimate(0.3, 0.0, 0.0, 3), 0.05);
  EXPECT_NEAR(estimate(0.3, 0.2, 0.0, 5), 0.2, 0.05);
  EXPECT_NEAR(estimate(0.3, 0.5, 0.0, 5), 0.5, 0.1);
  for (const std::uint64_t seed : {3u, 4u, 6u}) {
    EXPECT_EQ(estimate(1.0, 0.0, 0.0, seed), 0.0) << "seed " << seed;
  }
  const double half = estimate(1.0, 0.5, 0.0, 5);
  EXPECT_GT(half, 0.2);
  EXPECT_LT(half, 0.55);
}

TEST(KeypointDriftEstimator, WithoutTheSharedPartADriftNeighboursShareIsNotTheLandmarks) {
  // A smooth field that random-walks by 0.6 px per step reads as drift of each track; the
  // differences of neighbouring tracks cancel it and keep the independent 0.2 px.
  const Drift field{0.3, 0.2, 0.6, false};
  Drift removed = field;
  removed.remove_shared = true;
  for (const std::uint64_t seed : {5u, 7u}) {
    EXPECT_GT(estimate(field, seed), 0.3) << "seed " << seed;
    EXPECT_NEAR(estimate(removed, seed), 0.2, 0.07) << "seed " << seed;
  }
  // Without a field the differences measure the same drift, and white noise as none.
  EXPECT_NEAR(estimate(Drift{0.3, 0.2, 0.0, true}, 5), 0.2, 0.07);
  EXPECT_LT(estimate(Drift{0.3, 0.0, 0.0, true}, 3), 0.05);
  EXPECT_EQ(estimate(Drift{1.0, 0.0, 0.0, true}, 4), 0.0);
}

TEST(KeypointDriftEstimator, TheMotionsAreRefittedOnTheTracks) {
  // 2 mrad of motion error is 0.6 px at f = 300 px: added up at lag 2 it would read as a
  // drift of about that size.
  EXPECT_LT(estimate(0.3, 0.0, 0.0, 3, 0.002), 0.1);
  EXPECT_NEAR(estimate(0.3, 0.2, 0.0, 5, 0.002), 0.2, 0.05);
}

TEST(KeypointDriftEstimator, WrongMatchesAreGatedOut) {
  // 10 % wrong matches: each is tens of pixels off, in a link of one track or two.
  EXPECT_NEAR(estimate(0.3, 0.3, 0.1, 9), 0.3, 0.1);
}

TEST(KeypointDriftEstimator, BreaksTheChainWhenTheReferenceChanges) {
  const camera::PinholeCamera camera(test::scene_intrinsics());
  KeypointDriftConfig config;
  config.enabled = true;
  config.remove_shared = false;  // a residual per track
  config.min_residuals = 10;
  KeypointDriftEstimator estimator(config, 0.4);
  const Sequence s = sequence(50, 4, 0.3, 0.0, 0.0, 1);
  estimator.add(s.frames[0], s.frames[1], s.matches, s.T_prev_cur[0], camera);
  estimator.add(s.frames[2], s.frames[3], s.matches, s.T_prev_cur[2], camera);  // skips frame 1
  EXPECT_EQ(estimator.tracks(), 0u);
  EXPECT_EQ(estimator.sigma_px(), 0.4);  // the initial σ_d holds
  estimator.add(s.frames[3], s.frames[2], s.matches, core::inverse(s.T_prev_cur[2]), camera);
  EXPECT_EQ(estimator.tracks(), 50u);  // frame 3 was the last step's current frame
  EXPECT_LT(estimator.sigma_px(), 0.4);
}

TEST(KeypointDriftEstimator, DisabledKeepsTheConfiguredDrift) {
  const camera::PinholeCamera camera(test::scene_intrinsics());
  KeypointDriftConfig config;
  config.enabled = false;  // as config/paper.yaml
  KeypointDriftEstimator estimator(config, 0.2);
  const Sequence s = sequence(50, 5, 0.3, 1.0, 0.0, 1);
  for (std::size_t k = 1; k < s.frames.size(); ++k) {
    estimator.add(s.frames[k - 1], s.frames[k], s.matches, s.T_prev_cur[k - 1], camera);
  }
  EXPECT_EQ(estimator.sigma_px(), 0.2);
  EXPECT_EQ(estimator.tracks(), 0u);
}

TEST(ThreeFrameResiduals, TooFewTracksGiveNoneAndBadIndicesThrow) {
  const camera::PinholeCamera camera(test::scene_intrinsics());
  const Sequence s = sequence(20, 3, 0.3, 0.0, 0.0, 2);
  std::vector<Track> tracks;
  for (std::size_t i = 0; i < 20; ++i) {
    tracks.push_back({i, i, i});
  }
  const auto residuals = [&](std::size_t min_tracks) {
    return three_frame_residuals(s.frames[0].keypoints, s.frames[1].keypoints,
                                 s.frames[2].keypoints, tracks, s.T_prev_cur[0], s.T_prev_cur[1],
                                 camera, min_tracks, /*remove_shared=*/false);
  };
  const TrackResiduals r = residuals(12);
  EXPECT_EQ(r.lag1.size(), 40u);
  EXPECT_EQ(r.lag2.size(), 20u);
  EXPECT_TRUE(residuals(21).lag2.empty());
  tracks.push_back({0, 0, 20});
  EXPECT_THROW(static_cast<void>(residuals(12)), std::invalid_argument);
}

TEST(KeypointDriftEstimator, RejectsInvalidConfigurations) {
  KeypointDriftConfig config;
  config.min_residuals = config.window + 1;
  EXPECT_THROW(KeypointDriftEstimator(config, 0.0), ConfigError);
  config = {};
  config.min_tracks = 3;
  EXPECT_THROW(KeypointDriftEstimator(config, 0.0), ConfigError);
  config = {};
  config.max_sigma_px = 0.0;
  EXPECT_THROW(KeypointDriftEstimator(config, 0.0), ConfigError);
  EXPECT_THROW(KeypointDriftEstimator({}, -0.1), ConfigError);
}

}  // namespace
}  // namespace ekfslam::frontend
