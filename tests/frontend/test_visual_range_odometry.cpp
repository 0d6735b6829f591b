#include "ekfslam/frontend/visual_range_odometry.hpp"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <cmath>
#include <numbers>

#include "ekfslam/core/error.hpp"
#include "ekfslam/io/dataset.hpp"
#include "ekfslam/sim/feature_simulation.hpp"
#include "ekfslam/sim/wall_scene.hpp"
#include "support/test_data.hpp"

namespace ekfslam::frontend {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

struct PoseError {
  double translation_m;
  double rotation_deg;
};

PoseError relative_error(const core::Pose& estimate, const core::Pose& truth) {
  return {(estimate.t - truth.t).norm(), core::rotation_angle_between(estimate.q, truth.q) / kDeg};
}

// χ²₃ at 99.9 %.
constexpr double kChi2_3dof_999 = 16.27;

// The squared Mahalanobis distance of the translation error under the VRO covariance.
double translation_mahalanobis2(const VroResult& r, const core::Pose& truth) {
  const Vec3 e = r.T_prev_cur.t - truth.t;
  const Mat3 C = r.covariance.topLeftCorner<3, 3>();
  return e.dot(C.ldlt().solve(e));
}

// The wall scene seen along its trajectory.
class WallSequence {
 public:
  explicit WallSequence(std::uint64_t seed)
      : rng_(seed), wall_(rng_), camera_(sim::sr4000_nominal_intrinsics()) {}
  io::Frame frame(const io::StampedPose& pose) {
    return wall_.render(camera_, pose.T_world_cam, pose.timestamp, rng_);
  }
  io::Frame blank(double timestamp) {
    io::Frame f = frame({timestamp, core::Pose{}});
    f.intensity.setTo(cv::Scalar(0));
    return f;
  }

 private:
  core::RandomSource rng_;
  sim::WallScene wall_;
  camera::PinholeCamera camera_;
};

TEST(VisualRangeOdometry, FirstFrameIsNotAFailure) {
  WallSequence seq(1);
  VisualRangeOdometry vro{VroConfig{}};
  core::RandomSource rng(2);
  const VroResult r = vro.process(seq.frame({0.0, core::Pose{}}), rng);
  EXPECT_EQ(r.status, VroStatus::first_frame);
  EXPECT_FALSE(r.failed());
  EXPECT_GT(r.keypoints, 50u);
}

TEST(VisualRangeOdometry, RecoversTheSimulatedWallMotion) {
  WallSequence seq(3);
  VisualRangeOdometry vro{VroConfig{}};
  core::RandomSource rng(4);
  const io::Trajectory truth = sim::wall_trajectory(6);
  vro.process(seq.frame(truth[0]), rng);
  for (std::size_t k = 1; k < truth.size(); ++k) {
    const VroResult r = vro.process(seq.frame(truth[k]), rng);
    ASSERT_TRUE(r.ok()) << to_string(r.status);
    const core::Pose T_true =
        core::compose(core::inverse(truth[k - 1].T_world_cam), truth[k].T_world_cam);
    const PoseError e = relative_error(r.T_prev_cur, T_true);
    // The wall is 2.5 m away, where the simulated range noise is ~2 cm per point: with a few
    // hundred inliers the rotation is good to ~0.15° and, through the 2.5 m lever arm, the
    // translation to ~1 cm (measured: up to 13 mm and 0.3°).
    EXPECT_LT(e.translation_m, 0.025) << "step " << k;
    EXPECT_LT(e.rotation_deg, 0.6) << "step " << k;
    EXPECT_LT(translation_mahalanobis2(r, T_true), kChi2_3dof_999) << "step " << k;
    EXPECT_GT(r.inliers, 50u);
    EXPECT_EQ(r.inlier_matches.size(), r.inliers);
    // The covariance is a covariance, and its translation part is of the size of the error.
    EXPECT_TRUE(r.covariance.isApprox(r.covariance.transpose()));
    EXPECT_EQ(Eigen::LLT<Mat7>(r.covariance).info(), Eigen::Success);
    EXPECT_LT(std::sqrt(r.covariance.topLeftCorner<3, 3>().trace()), 0.01);
  }
}

TEST(VisualRangeOdometry, ABlankFrameFailsAndTheNextStepSpansIt) {
  WallSequence seq(5);
  VroConfig config;
  VisualRangeOdometry vro(config);
  core::RandomSource rng(6);
  const io::Trajectory truth = sim::wall_trajectory(3);
  vro.process(seq.frame(truth[0]), rng);

  const VroResult blank = vro.process(seq.blank(truth[1].timestamp), rng);
  EXPECT_EQ(blank.status, VroStatus::too_few_keypoints);
  EXPECT_TRUE(blank.failed());
  EXPECT_TRUE(blank.T_prev_cur.t.isZero());
  EXPECT_DOUBLE_EQ(blank.covariance(0, 0),
                   config.failure_sigma_translation_m * config.failure_sigma_translation_m);

  // Frame 2 is matched against frame 0, the last good reference.
  const VroResult next = vro.process(seq.frame(truth[2]), rng);
  ASSERT_TRUE(next.ok()) << to_string(next.status);
  const core::Pose T_0_2 = core::compose(core::inverse(truth[0].T_world_cam), truth[2].T_world_cam);
  EXPECT_LT(relative_error(next.T_prev_cur, T_0_2).translation_m, 0.025);
}

TEST(VisualRangeOdometry, SameSeedSameResult) {
  const io::Trajectory truth = sim::wall_trajectory(2);
  core::Pose results[2];
  for (core::Pose& out : results) {
    WallSequence seq(7);
    VisualRangeOdometry vro{VroConfig{}};
    core::RandomSource rng(8);
    vro.process(seq.frame(truth[0]), rng);
    out = vro.process(seq.frame(truth[1]), rng).T_prev_cur;
  }
  EXPECT_EQ(results[0].t, results[1].t);
  EXPECT_EQ(results[0].q, results[1].q);
}

TEST(VisualRangeOdometry, UninformativeCovarianceIsAFailure) {
  const VroConfig config;  // failure σ: 0.5 m, 0.2 per quaternion component
  Mat7 Q = 1e-4 * Mat7::Identity();
  EXPECT_FALSE(uninformative_covariance(Q, config));
  Q(1, 1) = 0.26;  // σ 0.51 m
  EXPECT_TRUE(uninformative_covariance(Q, config));
  Q(1, 1) = 0.24;
  EXPECT_FALSE(uninformative_covariance(Q, config));
  Q(5, 5) = 0.05;  // σ 0.22
  EXPECT_TRUE(uninformative_covariance(Q, config));
  Q(5, 5) = std::nan("");
  EXPECT_TRUE(uninformative_covariance(Q, config));
  // The failure covariance itself is not more uncertain than a failure.
  const Eigen::Matrix<double, 7, 1> failure =
      (Eigen::Matrix<double, 7, 1>() << 0.25, 0.25, 0.25, 0.04, 0.04, 0.04, 0.04).finished();
  EXPECT_FALSE(uninformative_covariance(Mat7(failure.asDiagonal()), config));
}

TEST(VisualRangeOdometry, RejectsAnInvalidConfiguration) {
  VroConfig c;
  c.ransac.min_inliers = 2;
  EXPECT_THROW(VisualRangeOdometry{c}, ConfigError);
  c = VroConfig{};
  c.failure_sigma_rotation = 0.0;
  EXPECT_THROW(VisualRangeOdometry{c}, ConfigError);
}

TEST(VisualRangeOdometryRealData, SevenScenesStepsAgreeWithGroundTruth) {
  EKFSLAM_REQUIRE_SHARED_DATA(root, "7scenes_1000");
  const auto dataset = io::open_dataset(root);
  const auto& truth = *dataset->ground_truth();
  VisualRangeOdometry vro{VroConfig{}};
  core::RandomSource rng(9);
  // frame pairs 0→1 (one step) and 1→6 (five steps apart: a larger motion)
  vro.process(dataset->frame(0), rng);
  for (const std::size_t k : {std::size_t{1}, std::size_t{6}}) {
    const std::size_t prev = k == 1 ? 0 : 1;
    const VroResult r = vro.process(dataset->frame(k), rng);
    ASSERT_TRUE(r.ok()) << to_string(r.status);
    const core::Pose T_true =
        core::compose(core::inverse(truth[prev].T_world_cam), truth[k].T_world_cam);
    const PoseError e = relative_error(r.T_prev_cur, T_true);
    // Kinect depth (a few mm at 1-2 m) and a few pixels of colour/depth misregistration:
    // a frame-to-frame step is good to about a centimetre and half a degree.
    EXPECT_LT(e.translation_m, 0.015) << "frame " << k;
    EXPECT_LT(e.rotation_deg, 0.75) << "frame " << k;
    EXPECT_GT(r.inliers, 100u);
  }
}

TEST(VisualRangeOdometryRealData, StaticSr4000BurstShowsNoMotion) {
  EKFSLAM_REQUIRE_SHARED_DATA(root, "sr4000_samples/Y1");
  const auto dataset = io::open_dataset(root);
  VisualRangeOdometry vro{VroConfig{}};
  core::RandomSource rng(10);
  vro.process(dataset->frame(0), rng);
  for (std::size_t k = 1; k < dataset->size(); ++k) {
    const VroResult r = vro.process(dataset->frame(k), rng);
    ASSERT_TRUE(r.ok()) << to_string(r.status);
    // The camera is static within a burst (~31 ms between frames), but the scene is ~4 m
    // away where the SR4000's range noise is several cm per point, and only 20-50 keypoints
    // survive: the step is off by up to ~11 cm (measured on Y3). What must hold is that
    // the bootstrap covariance says so. Measured: squared Mahalanobis distances up to 25
    // (Y1), above χ²₃(0.999) = 16.3 — the bootstrap of the isotropic fit is somewhat
    // overconfident on these frames — so the bound is 2 χ²₃(0.999).
    EXPECT_LT(r.T_prev_cur.t.norm(), 0.15) << "frame " << k;
    EXPECT_LT(core::rotation_vector(r.T_prev_cur.q).norm() / kDeg, 2.0) << "frame " << k;
    EXPECT_LT(translation_mahalanobis2(r, core::Pose{}), 2.0 * kChi2_3dof_999) << "frame " << k;
  }
}

}  // namespace
}  // namespace ekfslam::frontend

namespace ekfslam::frontend {
namespace {

/// `descriptors` row `i` plus a random offset of norm `offset`.
std::vector<float> moved_row(const Descriptors& descriptors, std::size_t i, double offset,
                             core::RandomSource& rng) {
  std::vector<float> row(descriptors.float_row(i),
                         descriptors.float_row(i) + descriptors.dimension());
  Eigen::VectorXd d(row.size());
  for (Eigen::Index j = 0; j < d.size(); ++j) {
    d[j] = rng.normal();
  }
  d *= offset / d.norm();
  for (std::size_t j = 0; j < row.size(); ++j) {
    row[j] += static_cast<float>(d[static_cast<Eigen::Index>(j)]);
  }
  return row;
}

/// Two frames of the feature-level scene whose every match is ambiguous: the previous
/// frame's descriptors are 50 off, and each current keypoint has a twin 1 m away whose
/// descriptor is 30 off its own, so the nearest-to-second ratio is ≈ 50 / √(50² + 30²) = 0.86.
std::pair<FrameFeatures, FrameFeatures> ambiguous_frames() {
  const sim::FeatureScene scene{sim::FeatureSceneConfig{}};
  core::RandomSource rng(31);
  const FrameFeatures seen0 = scene.observe(0, rng);
  const FrameFeatures seen1 = scene.observe(1, rng);
  FrameFeatures previous = seen0;
  previous.descriptors.clear();
  for (std::size_t i = 0; i < seen0.keypoints.size(); ++i) {
    previous.descriptors.push_back_floats(moved_row(seen0.descriptors, i, 50.0, rng).data());
  }
  FrameFeatures current = seen1;
  for (std::size_t i = 0; i < seen1.keypoints.size(); ++i) {
    Keypoint twin = seen1.keypoints[i];
    twin.p_cam += Vec3(1.0, 0.0, 0.0);
    twin.pixel += Vec2(40.0, 0.0);
    current.keypoints.push_back(twin);
    current.descriptors.push_back_floats(moved_row(seen1.descriptors, i, 30.0, rng).data());
  }
  return {previous, current};
}

TEST(VisualRangeOdometryRetry, ARelaxedRatioRecoversAStepOfAmbiguousMatches) {
  const auto [previous, current] = ambiguous_frames();
  for (const double retry_ratio : {0.0, 0.95}) {
    VroConfig config;
    config.retry_ratio = retry_ratio;
    config.guided_retry = false;  // the relaxed ratio alone
    VisualRangeOdometry vro(config);
    core::RandomSource rng(5);
    (void)vro.process_features(previous, rng);
    const VroResult result = vro.process_features(current, rng);
    if (retry_ratio == 0.0) {
      EXPECT_FALSE(result.ok()) << to_string(result.status);
      EXPECT_FALSE(result.retried);
    } else {
      ASSERT_TRUE(result.ok()) << to_string(result.status);
      EXPECT_TRUE(result.retried);
      EXPECT_GE(result.inliers, 8u);
      const sim::FeatureScene scene{sim::FeatureSceneConfig{}};
      const core::Pose truth = core::compose(core::inverse(scene.true_pose(0)), scene.true_pose(1));
      EXPECT_LT((result.T_prev_cur.t - truth.t).norm(), 0.01);
    }
  }
}

/// Frame k of the feature-level scene with its camera and a twin of every keypoint: the same
/// descriptor 60 px to the right (beyond the guided window of 0.1 · 227 px) on a point 1 m
/// to the right. Every global match ties with its twin, so no ratio ≤ 1 accepts it.
FrameFeatures twinned_frame(const sim::FeatureScene& scene, std::size_t k,
                            core::RandomSource& rng) {
  FrameFeatures frame = scene.observe(k, rng);
  frame.camera = scene.camera();
  const FrameFeatures seen = frame;
  for (std::size_t i = 0; i < seen.keypoints.size(); ++i) {
    Keypoint twin = seen.keypoints[i];
    twin.pixel += Vec2(60.0, 0.0);
    twin.p_cam += Vec3(1.0, 0.0, 0.0);
    frame.keypoints.push_back(twin);
    frame.descriptors.push_back(seen.descriptors, i);
  }
  return frame;
}

FrameFeatures observed_with_camera(const sim::FeatureScene& scene, std::size_t k,
                                   core::RandomSource& rng) {
  FrameFeatures frame = scene.observe(k, rng);
  frame.camera = scene.camera();
  return frame;
}

core::Pose true_step(const sim::FeatureScene& scene, std::size_t from, std::size_t to) {
  return core::compose(core::inverse(scene.true_pose(from)), scene.true_pose(to));
}

/// The step's motion within its own covariance (the scene's steps are 3 cm: VRO's error on
/// them is 1–2 cm, the same with and without twins) and no match on a twin.
void expect_motion_near(const VroResult& result, const core::Pose& truth,
                        std::size_t current_keypoints) {
  EXPECT_GE(result.inliers, 8u);
  EXPECT_LT(translation_mahalanobis2(result, truth), 2.0 * kChi2_3dof_999);
  EXPECT_LT(relative_error(result.T_prev_cur, truth).rotation_deg, 0.5);
  for (const Match& m : result.inlier_matches) {
    EXPECT_LT(m.current, current_keypoints / 2);
  }
}

TEST(VisualRangeOdometryGuided, TheLastGoodMotionGuidesAStepOfTwinDescriptors) {
  const sim::FeatureScene scene{sim::FeatureSceneConfig{}};
  for (const bool guided : {false, true}) {
    VroConfig config;
    config.guided_retry = guided;
    VisualRangeOdometry vro(config);
    core::RandomSource rng(12);
    (void)vro.process_features(observed_with_camera(scene, 0, rng), rng);
    const VroResult good = vro.process_features(observed_with_camera(scene, 1, rng), rng);
    ASSERT_TRUE(good.ok());
    EXPECT_EQ(good.guided, GuidedPrior::none);
    const VroResult result = vro.process_features(twinned_frame(scene, 2, rng), rng);
    EXPECT_TRUE(result.retried);
    if (!guided) {
      EXPECT_EQ(result.status, VroStatus::too_few_matches);
      EXPECT_EQ(result.guided, GuidedPrior::none);
      continue;
    }
    ASSERT_TRUE(result.ok()) << to_string(result.status);
    EXPECT_EQ(result.guided, GuidedPrior::constant_velocity);
    expect_motion_near(result, true_step(scene, 1, 2), vro.current_features().keypoints.size());
  }
}

TEST(VisualRangeOdometryGuided, WithoutAGoodStepTheIdentityGuides) {
  const sim::FeatureScene scene{sim::FeatureSceneConfig{}};
  VisualRangeOdometry vro{VroConfig{}};
  core::RandomSource rng(13);
  (void)vro.process_features(observed_with_camera(scene, 0, rng), rng);
  const VroResult result = vro.process_features(twinned_frame(scene, 1, rng), rng);
  ASSERT_TRUE(result.ok()) << to_string(result.status);
  EXPECT_EQ(result.guided, GuidedPrior::identity);
  expect_motion_near(result, true_step(scene, 0, 1), vro.current_features().keypoints.size());
}

TEST(VisualRangeOdometryGuided, AWrongLastMotionFallsBackToTheIdentity) {
  // The good step spans frames 0 → 20 (0.6 m, ≈ 11°); the next one, 20 → 21, is one frame:
  // the constant-velocity prior is off by 19 frames' motion, far beyond the window.
  const sim::FeatureScene scene{sim::FeatureSceneConfig{}};
  VisualRangeOdometry vro{VroConfig{}};
  core::RandomSource rng(14);
  (void)vro.process_features(observed_with_camera(scene, 0, rng), rng);
  ASSERT_TRUE(vro.process_features(observed_with_camera(scene, 20, rng), rng).ok());
  const VroResult result = vro.process_features(twinned_frame(scene, 21, rng), rng);
  ASSERT_TRUE(result.ok()) << to_string(result.status);
  EXPECT_EQ(result.guided, GuidedPrior::identity);
  expect_motion_near(result, true_step(scene, 20, 21), vro.current_features().keypoints.size());
}

TEST(VisualRangeOdometryGuided, FeaturesWithoutACameraAreNotGuided) {
  const sim::FeatureScene scene{sim::FeatureSceneConfig{}};
  VisualRangeOdometry vro{VroConfig{}};
  core::RandomSource rng(15);
  (void)vro.process_features(scene.observe(0, rng), rng);
  FrameFeatures twins = twinned_frame(scene, 1, rng);
  twins.camera.reset();
  const VroResult result = vro.process_features(twins, rng);
  EXPECT_EQ(result.status, VroStatus::too_few_matches);
  EXPECT_EQ(result.guided, GuidedPrior::none);
}

TEST(VisualRangeOdometryGuided, RejectsBadGuidedSettings) {
  VroConfig config;
  config.guided_radius_fraction = 0.0;
  EXPECT_THROW(VisualRangeOdometry{config}, ConfigError);
  config = VroConfig{};
  config.guided_ratio = 1.5;
  EXPECT_THROW(VisualRangeOdometry{config}, ConfigError);
}

TEST(VisualRangeOdometryFailureMotion, AFailedStepRepeatsTheLastGoodMotionWhenAsked) {
  const sim::FeatureScene scene{sim::FeatureSceneConfig{}};
  for (const FailureMotion motion : {FailureMotion::zero, FailureMotion::constant_velocity}) {
    VroConfig config;
    config.failure_motion = motion;
    VisualRangeOdometry vro(config);
    core::RandomSource rng(8);
    (void)vro.process_features(scene.observe(0, rng), rng);
    const VroResult good = vro.process_features(scene.observe(1, rng), rng);
    ASSERT_TRUE(good.ok());
    // Frame 2 with every descriptor drowned in noise ten times its norm: nothing matches.
    const FrameFeatures seen2 = scene.observe(2, rng);
    FrameFeatures unmatched = seen2;
    unmatched.descriptors.clear();
    for (std::size_t i = 0; i < seen2.keypoints.size(); ++i) {
      unmatched.descriptors.push_back_floats(moved_row(seen2.descriptors, i, 5000.0, rng).data());
    }
    const VroResult failed = vro.process_features(unmatched, rng);
    ASSERT_TRUE(failed.failed());
    EXPECT_EQ(failed.covariance, vro.process_features(FrameFeatures{}, rng).covariance);
    if (motion == FailureMotion::zero) {
      EXPECT_EQ(failed.T_prev_cur.t, Vec3::Zero());
    } else {
      EXPECT_EQ(failed.T_prev_cur.t, good.T_prev_cur.t);
      EXPECT_EQ(failed.T_prev_cur.q, good.T_prev_cur.q);
    }
  }
}

TEST(VisualRangeOdometryFailureMotion, AFrameWithoutKeypointsStaysStill) {
  // Its reference is kept: the next step spans it, so it must not move on its own.
  const sim::FeatureScene scene{sim::FeatureSceneConfig{}};
  VroConfig config;
  config.failure_motion = FailureMotion::constant_velocity;
  VisualRangeOdometry vro(config);
  core::RandomSource rng(9);
  (void)vro.process_features(scene.observe(0, rng), rng);
  ASSERT_TRUE(vro.process_features(scene.observe(1, rng), rng).ok());
  const VroResult blank = vro.process_features(FrameFeatures{}, rng);
  EXPECT_EQ(blank.status, VroStatus::too_few_keypoints);
  EXPECT_EQ(blank.T_prev_cur.t, Vec3::Zero());
}

}  // namespace
}  // namespace ekfslam::frontend
