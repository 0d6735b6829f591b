#pragma once
// Visual-range odometry (SPEC §2): the pose change between consecutive frames from SIFT
// (or ORB) matches on the intensity images and the 3-D points under them, with its
// bootstrap covariance. Failures are values (SPEC §8): zero motion (or the last good one,
// VroConfig::failure_motion) with a large covariance.

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "ekfslam/core/pose.hpp"
#include "ekfslam/core/random.hpp"
#include "ekfslam/frontend/feature_extractor.hpp"
#include "ekfslam/frontend/features.hpp"
#include "ekfslam/frontend/rigid_ransac.hpp"
#include "ekfslam/io/frame.hpp"

namespace ekfslam::frontend {

/// How the pose change is fitted to the RANSAC inliers (and to each bootstrap resample).
enum class VroFit {
  horn,         ///< isotropic least squares (SPEC §2.4)
  anisotropic,  ///< Horn, then Gauss–Newton on the points' ray-aligned noise (beyond the paper)
};

/// The motion of a failed step whose frame becomes the reference (too few matches or
/// inliers, a degenerate fit, no covariance).
enum class FailureMotion {
  zero,               ///< no motion (SPEC §8)
  constant_velocity,  ///< the last good step's motion again (docs/method.md)
};

struct VroConfig {
  VroFit fit = VroFit::horn;
  FeatureConfig features;
  MatchConfig matching;
  RansacConfig ransac;
  BootstrapConfig bootstrap;
  /// The covariance of the zero-motion step used when VRO fails (SPEC §8):
  /// standard deviations of Δr [m] and of each component of Δq.
  double failure_sigma_translation_m = 0.5;
  double failure_sigma_rotation = 0.2;
  /// [extension] The failed step's motion (its covariance is the failure covariance either
  /// way). A frame with too few keypoints or a frozen one stays zero motion: the next step
  /// spans it from the kept reference.
  FailureMotion failure_motion = FailureMotion::constant_velocity;
  /// [extension] Recovery (docs/method.md): when the matches of SPEC §2.3 are too few or
  /// RANSAC finds too few inliers, match again with Lowe's ratio relaxed to this (the mutual
  /// check kept) and run RANSAC on those; the 3-D RANSAC's min_inliers verifies what the
  /// looser ratio test no longer does. 0 (or ≤ matching.ratio) = no retry (the paper).
  double retry_ratio = 0.95;
  /// [extension] Guided retry (docs/method.md): when the retry fails as well (too few
  /// matches or inliers), match each reference keypoint only against the current keypoints
  /// within guided_radius_fraction · the image diagonal of the pixel where the last good
  /// step's motion (constant velocity) predicts it, then, if that fails too or there is no
  /// good step yet, where the identity predicts it (guided_matching.hpp); the same RANSAC
  /// verifies. Needs the features' camera (FrameFeatures::camera). false = none (the paper).
  bool guided_retry = true;
  double guided_radius_fraction = 0.1;
  /// Lowe's ratio among the candidates of one window.
  double guided_ratio = 0.8;
};

/// Throws ConfigError naming the field when a value is out of range.
void validate(const VroConfig& config);

enum class VroStatus {
  ok,
  first_frame,        ///< nothing to match against yet (identity, not a failure)
  too_few_keypoints,  ///< the frame has fewer usable keypoints than ransac.min_inliers
  too_few_matches,
  too_few_inliers,
  degenerate,  ///< RANSAC found no non-degenerate sample
  /// the bootstrap failed (degenerate inlier set), or its spread is wider than a failure's
  /// (uninformative_covariance)
  no_covariance,
  frozen_frame,  ///< the frame repeats the reference frame exactly (a frozen sensor)
};

/// "ok", "first_frame", "too_few_keypoints", ...
const char* to_string(VroStatus status);

/// Whether a step's covariance (7×7 over [Δr, Δq]) says less than a failed step's: some
/// variance of Δr above failure_sigma_translation_m² or of Δq above failure_sigma_rotation².
/// Such a step is a failure (no_covariance): inliers that do not determine the motion (nearly
/// collinear points, whose bootstrap refits scatter by metres) are no measurement.
[[nodiscard]] bool uninformative_covariance(const Mat7& covariance, const VroConfig& config);

/// The motion prior of the guided retry a step ended with (VroConfig::guided_retry).
enum class GuidedPrior {
  none,               ///< no guided retry
  constant_velocity,  ///< predicted with the last good step's motion
  identity,           ///< predicted with no motion
};

/// "none", "constant_velocity", "identity".
[[nodiscard]] const char* to_string(GuidedPrior prior);

struct VroTiming {
  double features_ms = 0.0;
  double matching_ms = 0.0;
  double ransac_ms = 0.0;
  double covariance_ms = 0.0;
};

struct VroResult {
  VroStatus status = VroStatus::first_frame;
  /// The pose of camera k in camera k−1's frame (SPEC §2.5); when not ok, identity or the
  /// last good step's (VroConfig::failure_motion).
  core::Pose T_prev_cur;
  /// 7×7 covariance over [Δr, Δq] (SPEC §2.6); the failure covariance when not ok.
  Mat7 covariance = Mat7::Zero();
  std::size_t keypoints = 0;   ///< usable keypoints of frame k
  std::size_t matches = 0;     ///< descriptor matches k−1 ↔ k
  std::size_t inliers = 0;     ///< RANSAC inliers
  std::size_t iterations = 0;  ///< RANSAC hypotheses
  bool retried = false;        ///< matched again with VroConfig::retry_ratio
  /// The prior of the guided retry (VroConfig::guided_retry) whose result this is: the
  /// last one tried when none succeeded.
  GuidedPrior guided = GuidedPrior::none;
  /// The inlier matches (indices into previous_features() / current_features()).
  std::vector<Match> inlier_matches;
  /// Every descriptor match RANSAC ran on (the same indices; wrong ones included).
  std::vector<Match> descriptor_matches;
  VroTiming timing;

  bool ok() const { return status == VroStatus::ok; }
  /// A failed step (not ok and not the first frame): the estimators flag it.
  bool failed() const { return status != VroStatus::ok && status != VroStatus::first_frame; }
};

class VisualRangeOdometry {
 public:
  /// Throws ConfigError on an invalid configuration.
  explicit VisualRangeOdometry(const VroConfig& config);

  /// Extracts the features of `frame` and estimates its pose relative to the previous
  /// frame. After a step whose frame has too few usable keypoints (a blank, saturated or
  /// invalid frame) or repeats the reference exactly (a frozen sensor: real frames always
  /// differ by their noise), the previous frame stays the reference, so the next step
  /// measures the motion across the bad frame; after any other result the frame becomes the
  /// reference.
  VroResult process(const io::Frame& frame, core::RandomSource& rng);

  /// The same for features extracted elsewhere (the feature-level simulation, sim/
  /// feature_simulation.hpp): process(frame) is extract(frame), then this. Leaves
  /// timing.features_ms at 0.
  VroResult process_features(FrameFeatures features, core::RandomSource& rng);

  /// Features of the frame of the last process() call.
  const FrameFeatures& current_features() const { return current_; }
  /// Features of the reference frame that call matched against.
  const FrameFeatures& previous_features() const { return previous_; }

  /// Whether the next process() matches against current_features() (see process()).
  bool current_becomes_reference() const { return current_is_next_; }

  /// Forgets the reference frame: the next process() is a first frame.
  void reset();

  const VroConfig& config() const { return config_; }

 private:
  /// `result` with the failure status, zero motion and the failure covariance.
  VroResult failure(VroStatus status, VroResult result) const;
  /// The failure motion of VroConfig::failure_motion on a failed `result`; an ok one is
  /// remembered as the last good motion.
  VroResult with_failure_motion(VroResult result);
  /// SPEC §2.3–2.6 on previous_ ↔ current_ with `matching`, from `result` (keypoints set).
  VroResult match_and_fit(const MatchConfig& matching, core::RandomSource& rng,
                          VroResult result) const;
  /// The guided retry with the prior T_prev_cur: windowed matches, then fit_matches.
  [[nodiscard]] VroResult guided_match_and_fit(const core::Pose& T_prev_cur,
                                               core::RandomSource& rng, VroResult result) const;
  /// SPEC §2.4–2.6 on `matches` (previous_ ↔ current_), from `result` (keypoints set).
  [[nodiscard]] VroResult fit_matches(const std::vector<Match>& matches, core::RandomSource& rng,
                                      VroResult result) const;

  VroConfig config_;
  FeatureExtractor extractor_;
  FrameFeatures previous_;
  FrameFeatures current_;
  bool has_previous_ = false;     ///< previous_ holds a reference frame
  bool current_is_next_ = false;  ///< the next call takes current_ as its reference
  core::Pose last_motion_;        ///< T_prev_cur of the last ok step
  bool has_last_motion_ = false;
};

}  // namespace ekfslam::frontend
