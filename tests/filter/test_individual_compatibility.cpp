// Individually compatible matching (SPEC §4.B): visibility, the χ²₂ search ellipse, the
// descriptor limits, contested keypoints, and a synthetic scene with distractors.

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <vector>

#include "ekfslam/filter/individual_compatibility.hpp"
#include "ekfslam/filter/state_operations.hpp"
#include "filter_fixtures.hpp"

namespace ekfslam::filter {
namespace {

using frontend::DescriptorKind;
using frontend::Descriptors;
using frontend::FrameFeatures;

constexpr std::size_t kSiftDimension = 128;

/// A camera at the world origin looking along +Z, with a small pose covariance.
EkfState state_with_features(const std::vector<Vec3>& p_cams, const Mat3& cov_pcam) {
  Mat7 P_pose = Mat7::Zero();
  P_pose.diagonal() << 1e-4, 1e-4, 1e-4, 1e-5, 1e-5, 1e-5, 1e-5;
  EkfState state = make_initial_state(core::Pose{}, P_pose);
  std::vector<NewFeature> features;
  for (const Vec3& p : p_cams) {
    features.push_back(NewFeature{p, cov_pcam, features.size()});
  }
  add_features(state, features);
  return state;
}

Mat3 isotropic(double sigma_m) {
  return sigma_m * sigma_m * Mat3::Identity();
}

/// SIFT-like rows, components uniform in [0, 100) (random pairs lie ~460 apart).
Descriptors random_sift(core::RandomSource& rng, std::size_t rows) {
  Descriptors d(DescriptorKind::float_l2, kSiftDimension);
  std::vector<float> row(kSiftDimension);
  for (std::size_t r = 0; r < rows; ++r) {
    for (float& v : row) {
      v = static_cast<float>(rng.uniform(0.0, 100.0));
    }
    d.push_back_floats(row.data());
  }
  return d;
}

/// Row `i` of `d` with component 0 moved by `offset` (L2 distance |offset| from the row).
void push_shifted(Descriptors& out, const Descriptors& d, std::size_t i, float offset) {
  std::vector<float> row(d.float_row(i), d.float_row(i) + d.dimension());
  row[0] += offset;
  out.push_back_floats(row.data());
}

void add_keypoint(FrameFeatures& frame, const Vec2& pixel) {
  frontend::Keypoint kp;
  kp.pixel = pixel;
  frame.keypoints.push_back(kp);
}

FrameFeatures empty_frame(const Descriptors& like) {
  FrameFeatures frame;
  frame.descriptors = Descriptors(like.kind(), like.dimension());
  return frame;
}

/// ĥ + L w √nis with L Lᵀ = S and w the unit vector at `angle`: a pixel whose NIS is `nis`.
Vec2 pixel_at_nis(const PredictedObservation& p, double nis, double angle) {
  const Eigen::LLT<Mat2> llt(p.S);
  const Vec2 w(std::cos(angle), std::sin(angle));
  return p.pixel + Mat2(llt.matrixL()) * (std::sqrt(nis) * w);
}

IndividualCompatibilityResult run(const EkfState& state, const Descriptors& map,
                                  const FrameFeatures& frame,
                                  const IndividualCompatibilityConfig& config = {}) {
  return find_individually_compatible_matches(state, map, frame, test::sr4000_camera(), config,
                                              UpdateConfig{});
}

std::vector<std::size_t> visible_indices(const IndividualCompatibilityResult& r) {
  std::vector<std::size_t> out;
  for (const PredictedFeature& f : r.predicted_visible) {
    out.push_back(f.feature);
  }
  return out;
}

TEST(IndividualCompatibility, PredictedVisibleOnlyInFrontAndInsideTheImage) {
  const camera::PinholeCamera camera = test::sr4000_camera();
  // In view; behind the camera; far right of the image; near the right edge (u ≈ 162).
  const EkfState state = state_with_features(
      {{0.0, 0.0, 2.0}, {0.0, 0.0, -2.0}, {5.0, 0.0, 2.0}, {0.69, 0.0, 2.0}}, isotropic(0.01));
  core::RandomSource rng(1);
  const Descriptors map = random_sift(rng, 4);
  const FrameFeatures frame = empty_frame(map);
  EXPECT_EQ(visible_indices(run(state, map, frame)), (std::vector<std::size_t>{0, 3}));
  const std::optional<PredictedObservation> edge =
      predict_observation(state, 3, camera, UpdateConfig{});
  ASSERT_TRUE(edge);
  ASSERT_GT(edge->pixel.x(), 161.0);  // distortion pulls it in from 240
  IndividualCompatibilityConfig margin;
  margin.image_margin_px = 15.0;
  EXPECT_EQ(visible_indices(run(state, map, frame, margin)), (std::vector<std::size_t>{0}));
  EXPECT_TRUE(run(state, map, frame).matches.empty());
}

TEST(IndividualCompatibility, EllipseGateRejectsJustOutsideEvenWithAPerfectDescriptor) {
  Mat3 cov;  // correlated lateral uncertainty: a tilted ellipse
  cov << 4e-4, 2.4e-4, 0.0, 2.4e-4, 4e-4, 0.0, 0.0, 0.0, 1e-4;
  const EkfState state = state_with_features({{0.2, 0.1, 2.0}}, cov);
  const PredictedObservation p = *predict_observation(state, 0, test::sr4000_camera(), {});
  ASSERT_GT(p.S(0, 1) / std::sqrt(p.S(0, 0) * p.S(1, 1)), 0.4);
  core::RandomSource rng(2);
  const Descriptors map = random_sift(rng, 1);

  for (const double angle : {0.3, 1.9, 4.0}) {
    FrameFeatures frame = empty_frame(map);
    add_keypoint(frame, pixel_at_nis(p, 9.40, angle));  // outside 9.21, descriptor identical
    push_shifted(frame.descriptors, map, 0, 0.0f);
    // Inside the ellipse's bounding box, against its tilt: far outside the ellipse.
    const double du = 0.95 * std::sqrt(9.21 * p.S(0, 0));
    const double dv = 0.95 * std::sqrt(9.21 * p.S(1, 1));
    add_keypoint(frame, p.pixel + Vec2(du, -dv));
    push_shifted(frame.descriptors, map, 0, 0.0f);
    EXPECT_TRUE(run(state, map, frame).matches.empty()) << angle;

    add_keypoint(frame, pixel_at_nis(p, 9.00, angle));  // inside, a worse descriptor
    push_shifted(frame.descriptors, map, 0, 100.0f);
    const IndividualCompatibilityResult r = run(state, map, frame);
    ASSERT_EQ(r.matches.size(), 1u) << angle;
    EXPECT_EQ(r.matches[0].keypoint, 2u);
    EXPECT_NEAR(r.matches[0].prior_nis, 9.0, 1e-9);
    EXPECT_NEAR(r.matches[0].descriptor_distance, 100.0, 1e-4);
  }
}

TEST(IndividualCompatibility, SiftDescriptorLimit) {
  const EkfState state = state_with_features({{0.0, 0.0, 2.0}}, isotropic(0.01));
  const PredictedObservation p = *predict_observation(state, 0, test::sr4000_camera(), {});
  core::RandomSource rng(3);
  const Descriptors map = random_sift(rng, 1);
  FrameFeatures frame = empty_frame(map);
  add_keypoint(frame, p.pixel);
  push_shifted(frame.descriptors, map, 0, 260.0f);
  EXPECT_TRUE(run(state, map, frame).matches.empty());  // 260 ≥ 250
  IndividualCompatibilityConfig loose;
  loose.max_descriptor_distance_l2 = 300.0;
  EXPECT_EQ(run(state, map, frame, loose).matches.size(), 1u);

  add_keypoint(frame, p.pixel + Vec2(1.0, 0.0));
  push_shifted(frame.descriptors, map, 0, -240.0f);
  const IndividualCompatibilityResult r = run(state, map, frame);
  ASSERT_EQ(r.matches.size(), 1u);
  EXPECT_EQ(r.matches[0].keypoint, 1u);
  EXPECT_NEAR(r.matches[0].descriptor_distance, 240.0, 1e-3);
}

TEST(IndividualCompatibility, OrbHammingLimit) {
  const EkfState state = state_with_features({{0.0, 0.0, 2.0}}, isotropic(0.01));
  const PredictedObservation p = *predict_observation(state, 0, test::sr4000_camera(), {});
  constexpr std::size_t kBytes = 32;
  core::RandomSource rng(4);
  std::vector<std::uint8_t> row(kBytes);
  for (std::uint8_t& b : row) {
    b = static_cast<std::uint8_t>(rng.uniform_index(256));
  }
  Descriptors map(DescriptorKind::binary_hamming, kBytes);
  map.push_back_bytes(row.data());
  auto flipped = [&](int bits) {  // `bits` differing bits, one per byte then wrapping
    std::vector<std::uint8_t> out = row;
    for (int b = 0; b < bits; ++b) {
      out[static_cast<std::size_t>(b) % kBytes] ^= static_cast<std::uint8_t>(1u << (b / 32));
    }
    return out;
  };
  FrameFeatures frame = empty_frame(map);
  add_keypoint(frame, p.pixel);
  frame.descriptors.push_back_bytes(flipped(65).data());
  EXPECT_TRUE(run(state, map, frame).matches.empty());
  add_keypoint(frame, p.pixel);
  frame.descriptors.push_back_bytes(flipped(63).data());
  const IndividualCompatibilityResult r = run(state, map, frame);
  ASSERT_EQ(r.matches.size(), 1u);
  EXPECT_EQ(r.matches[0].keypoint, 1u);
  EXPECT_EQ(r.matches[0].descriptor_distance, 63.0);
}

TEST(IndividualCompatibility, BestDescriptorInsideTheEllipseWinsOverTheNearestPixel) {
  const EkfState state = state_with_features({{0.0, 0.0, 2.0}}, isotropic(0.02));
  const PredictedObservation p = *predict_observation(state, 0, test::sr4000_camera(), {});
  core::RandomSource rng(5);
  const Descriptors map = random_sift(rng, 1);
  FrameFeatures frame = empty_frame(map);
  add_keypoint(frame, p.pixel + Vec2(0.2, 0.1));
  push_shifted(frame.descriptors, map, 0, 150.0f);
  add_keypoint(frame, pixel_at_nis(p, 4.0, 2.0));
  push_shifted(frame.descriptors, map, 0, 50.0f);
  const IndividualCompatibilityResult r = run(state, map, frame);
  ASSERT_EQ(r.matches.size(), 1u);
  EXPECT_EQ(r.matches[0].keypoint, 1u);
  EXPECT_EQ(r.matches[0].pixel, frame.keypoints[1].pixel);
  EXPECT_NEAR(r.matches[0].prior_nis, 4.0, 1e-9);
}

TEST(IndividualCompatibility, ContestedKeypointGoesToTheSmallerDistanceAndTheOtherHasNone) {
  // Features 0 and 1 close together (overlapping ellipses); feature 2 elsewhere.
  const EkfState state =
      state_with_features({{0.0, 0.0, 2.0}, {0.02, 0.0, 2.0}, {-0.4, 0.2, 2.0}}, isotropic(0.02));
  const camera::PinholeCamera camera = test::sr4000_camera();
  const PredictedObservation p0 = *predict_observation(state, 0, camera, {});
  const PredictedObservation p1 = *predict_observation(state, 1, camera, {});
  const PredictedObservation p2 = *predict_observation(state, 2, camera, {});
  core::RandomSource rng(6);
  const Descriptors base = random_sift(rng, 2);
  Descriptors map(DescriptorKind::float_l2, kSiftDimension);
  map.push_back(base, 0);              // feature 0: A
  push_shifted(map, base, 0, 100.0f);  // feature 1: A + 100 e₀
  map.push_back(base, 1);              // feature 2: unrelated
  for (const std::size_t winner : {0u, 1u}) {
    const std::size_t loser = 1 - winner;
    FrameFeatures frame = empty_frame(map);
    // Keypoint 0, in both ellipses: A + 30 e₀ (30 from feature 0, 70 from feature 1) or
    // A + 70 e₀.
    add_keypoint(frame, 0.5 * (p0.pixel + p1.pixel));
    push_shifted(frame.descriptors, base, 0, winner == 0 ? 30.0f : 70.0f);
    // Keypoint 1, in the loser's ellipse: its second best (distance 200).
    add_keypoint(frame, (loser == 0 ? p0 : p1).pixel + Vec2(0.3, -0.2));
    push_shifted(frame.descriptors, map, loser, 200.0f);
    add_keypoint(frame, p2.pixel);
    push_shifted(frame.descriptors, map, 2, 10.0f);

    const IndividualCompatibilityResult r = run(state, map, frame);
    EXPECT_EQ(r.lost_contested, 1u) << winner;
    ASSERT_EQ(r.matches.size(), 2u) << winner;  // the loser has no ICM, not its second best
    EXPECT_EQ(r.matches[0].feature, winner);
    EXPECT_EQ(r.matches[0].keypoint, 0u);
    EXPECT_NEAR(r.matches[0].descriptor_distance, 30.0, 1e-3);
    EXPECT_EQ(r.matches[1].feature, 2u);
    EXPECT_EQ(r.matches[1].keypoint, 2u);
  }
}

TEST(IndividualCompatibility, SyntheticSceneWithDistractorsFindsTheTrueKeypoints) {
  const camera::PinholeCamera camera = test::sr4000_camera();
  core::RandomSource rng(7);
  constexpr std::size_t kFeatures = 50;
  constexpr std::size_t kDistractors = 550;
  // Landmarks seen from the origin; the map holds them with noise from their covariance.
  std::vector<Vec3> truth;
  std::vector<Vec3> estimated;
  const double sigma = 0.01;
  for (std::size_t i = 0; i < kFeatures; ++i) {
    truth.push_back(test::random_point_in_view(rng));
    estimated.push_back(truth.back() + rng.normal_vec3(sigma));
  }
  const EkfState state = state_with_features(estimated, isotropic(sigma));
  const Descriptors map = random_sift(rng, kFeatures);
  // Keypoints: the true projections + 0.5 px noise with the map row + N(0, 3) per component,
  // and distractors anywhere with random rows, all shuffled.
  std::vector<std::size_t> order(kFeatures + kDistractors);
  for (std::size_t k = 0; k < order.size(); ++k) {
    order[k] = k;
  }
  std::shuffle(order.begin(), order.end(), rng.engine());
  const Descriptors distractors = random_sift(rng, kDistractors);
  FrameFeatures frame = empty_frame(map);
  std::vector<std::size_t> true_keypoint(kFeatures);
  std::vector<float> row(kSiftDimension);
  for (std::size_t k = 0; k < order.size(); ++k) {
    const std::size_t source = order[k];
    if (source < kFeatures) {
      true_keypoint[source] = k;
      const Vec2 pixel = *camera.project(truth[source]);
      add_keypoint(frame, pixel + Vec2(rng.normal(0.0, 0.5), rng.normal(0.0, 0.5)));
      for (std::size_t c = 0; c < kSiftDimension; ++c) {
        row[c] = map.float_row(source)[c] + static_cast<float>(rng.normal(0.0, 3.0));
      }
      frame.descriptors.push_back_floats(row.data());
    } else {
      add_keypoint(frame, Vec2(rng.uniform(0.0, 175.0), rng.uniform(0.0, 143.0)));
      frame.descriptors.push_back(distractors, source - kFeatures);
    }
  }

  const IndividualCompatibilityResult r = run(state, map, frame);
  EXPECT_EQ(r.predicted_visible.size(), kFeatures);
  EXPECT_GE(r.matches.size(), kFeatures - 2);  // a true pixel falls outside 9.21 at ~1 %
  for (const IndividuallyCompatibleMatch& match : r.matches) {
    EXPECT_EQ(match.keypoint, true_keypoint[match.feature]) << match.feature;
    EXPECT_EQ(match.pixel, frame.keypoints[match.keypoint].pixel);
    const PredictedObservation p = *predict_observation(state, match.feature, camera, {});
    EXPECT_EQ(match.prior.pixel, p.pixel);
    EXPECT_EQ(match.prior.S, p.S);
    EXPECT_NEAR(match.prior_nis, normalized_innovation_squared(match.pixel - p.pixel, p.S), 1e-9);
    EXPECT_LT(match.prior_nis, 9.2104);
    EXPECT_NEAR(match.descriptor_distance,
                map.distance(match.feature, frame.descriptors, match.keypoint), 1e-9);
  }
  for (std::size_t j = 1; j < r.matches.size(); ++j) {
    EXPECT_LT(r.matches[j - 1].feature, r.matches[j].feature);
  }
}

TEST(IndividualCompatibility, RejectsMisalignedInputs) {
  const EkfState state = state_with_features({{0.0, 0.0, 2.0}, {0.1, 0.0, 2.0}}, isotropic(0.01));
  core::RandomSource rng(8);
  const Descriptors map = random_sift(rng, 2);
  FrameFeatures frame = empty_frame(map);
  add_keypoint(frame, Vec2(88.0, 71.0));
  EXPECT_THROW(run(state, map, frame), std::invalid_argument);  // 0 rows for 1 keypoint
  frame.descriptors.push_back(map, 0);
  EXPECT_NO_THROW(run(state, map, frame));
  const Descriptors short_map = random_sift(rng, 1);
  EXPECT_THROW(run(state, short_map, frame), std::invalid_argument);
  FrameFeatures orb;
  orb.descriptors = Descriptors(DescriptorKind::binary_hamming, 32);
  const std::vector<std::uint8_t> bytes(32, 0);
  orb.descriptors.push_back_bytes(bytes.data());
  add_keypoint(orb, Vec2(88.0, 71.0));
  EXPECT_THROW(run(state, map, orb), std::invalid_argument);
  IndividualCompatibilityConfig bad;
  bad.gate_probability = 1.0;
  EXPECT_THROW(run(state, map, frame, bad), std::invalid_argument);
}

}  // namespace
}  // namespace ekfslam::filter
