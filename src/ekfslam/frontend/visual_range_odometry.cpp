#include "ekfslam/frontend/visual_range_odometry.hpp"

#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "ekfslam/core/error.hpp"
#include "ekfslam/core/stopwatch.hpp"
#include "ekfslam/frontend/anisotropic_fit.hpp"
#include "ekfslam/frontend/guided_matching.hpp"

namespace ekfslam::frontend {
namespace {

bool positive(double x) {
  return std::isfinite(x) && x > 0.0;
}

/// Whether `a` repeats `b` exactly: the same keypoints at the same pixels, with the same 3-D
/// points and descriptors.
bool same_features(const FrameFeatures& a, const FrameFeatures& b) {
  if (a.keypoints.size() != b.keypoints.size() || a.descriptors.kind() != b.descriptors.kind() ||
      a.descriptors.dimension() != b.descriptors.dimension() ||
      a.descriptors.size() != b.descriptors.size()) {
    return false;
  }
  for (std::size_t i = 0; i < a.keypoints.size(); ++i) {
    if (a.keypoints[i].pixel != b.keypoints[i].pixel ||
        a.keypoints[i].p_cam != b.keypoints[i].p_cam ||
        a.descriptors.distance(i, b.descriptors, i) != 0.0) {
      return false;
    }
  }
  return true;
}

/// Whether a step may be retried: its matches were too few, or too few of them agreed.
bool retryable(const VroResult& r) {
  return r.status == VroStatus::too_few_matches || r.status == VroStatus::too_few_inliers;
}

/// `later`, an attempt made after `earlier` failed, with the time of both.
VroResult after(const VroResult& earlier, VroResult later) {
  later.timing.matching_ms += earlier.timing.matching_ms;
  later.timing.ransac_ms += earlier.timing.ransac_ms;
  later.timing.covariance_ms += earlier.timing.covariance_ms;
  return later;
}

}  // namespace

void validate(const VroConfig& c) {
  require_config(positive(c.ransac.inlier_base_m), "ransac.inlier_base_m", "> 0",
                 c.ransac.inlier_base_m);
  require_config(std::isfinite(c.ransac.inlier_depth_ratio) && c.ransac.inlier_depth_ratio >= 0.0,
                 "ransac.inlier_depth_ratio", ">= 0", c.ransac.inlier_depth_ratio);
  require_config(c.ransac.confidence > 0.0 && c.ransac.confidence < 1.0, "ransac.confidence",
                 "in (0, 1)", c.ransac.confidence);
  require_config(c.ransac.max_iterations >= 1, "ransac.max_iterations", ">= 1",
                 static_cast<double>(c.ransac.max_iterations));
  require_config(c.ransac.min_inliers >= 3, "ransac.min_inliers", ">= 3",
                 static_cast<double>(c.ransac.min_inliers));
  require_config(c.bootstrap.resamples >= 10, "bootstrap.resamples", ">= 10",
                 static_cast<double>(c.bootstrap.resamples));
  require_config(positive(c.bootstrap.translation_floor_m), "bootstrap.translation_floor_m", "> 0",
                 c.bootstrap.translation_floor_m);
  require_config(positive(c.bootstrap.rotation_floor), "bootstrap.rotation_floor", "> 0",
                 c.bootstrap.rotation_floor);
  require_config(positive(c.failure_sigma_translation_m), "vro.failure_sigma_translation_m", "> 0",
                 c.failure_sigma_translation_m);
  require_config(positive(c.failure_sigma_rotation), "vro.failure_sigma_rotation", "> 0",
                 c.failure_sigma_rotation);
  require_config(c.matching.ratio > 0.0 && c.matching.ratio <= 1.0, "matching.ratio", "in (0, 1]",
                 c.matching.ratio);
  require_config(c.retry_ratio >= 0.0 && c.retry_ratio <= 1.0, "vro.retry_ratio",
                 "in [0, 1] (0 = no retry)", c.retry_ratio);
  require_config(positive(c.guided_radius_fraction) && c.guided_radius_fraction <= 1.0,
                 "vro.guided_radius_fraction", "in (0, 1]", c.guided_radius_fraction);
  require_config(c.guided_ratio > 0.0 && c.guided_ratio <= 1.0, "vro.guided_ratio", "in (0, 1]",
                 c.guided_ratio);
}

const char* to_string(VroStatus status) {
  switch (status) {
    case VroStatus::ok:
      return "ok";
    case VroStatus::first_frame:
      return "first_frame";
    case VroStatus::too_few_keypoints:
      return "too_few_keypoints";
    case VroStatus::too_few_matches:
      return "too_few_matches";
    case VroStatus::too_few_inliers:
      return "too_few_inliers";
    case VroStatus::degenerate:
      return "degenerate";
    case VroStatus::no_covariance:
      return "no_covariance";
    case VroStatus::frozen_frame:
      return "frozen_frame";
  }
  return "unknown";
}

const char* to_string(GuidedPrior prior) {
  switch (prior) {
    case GuidedPrior::none:
      return "none";
    case GuidedPrior::constant_velocity:
      return "constant_velocity";
    case GuidedPrior::identity:
      return "identity";
  }
  return "unknown";
}

bool uninformative_covariance(const Mat7& covariance, const VroConfig& config) {
  const double st2 = config.failure_sigma_translation_m * config.failure_sigma_translation_m;
  const double sq2 = config.failure_sigma_rotation * config.failure_sigma_rotation;
  const auto d = covariance.diagonal();
  return !d.allFinite() || (d.head<3>().array() > st2).any() || (d.tail<4>().array() > sq2).any();
}

VisualRangeOdometry::VisualRangeOdometry(const VroConfig& config)
    : config_(config), extractor_(config.features) {
  validate(config_);
}

void VisualRangeOdometry::reset() {
  has_previous_ = false;
  current_is_next_ = false;
  has_last_motion_ = false;
  previous_ = FrameFeatures{};
  current_ = FrameFeatures{};
}

VroResult VisualRangeOdometry::failure(VroStatus status, VroResult result) const {
  result.status = status;
  result.T_prev_cur = core::Pose{};
  result.inlier_matches.clear();
  const double st = config_.failure_sigma_translation_m;
  const double sq = config_.failure_sigma_rotation;
  result.covariance.setZero();
  result.covariance.diagonal() << st * st, st * st, st * st, sq * sq, sq * sq, sq * sq, sq * sq;
  return result;
}

VroResult VisualRangeOdometry::process(const io::Frame& frame, core::RandomSource& rng) {
  const auto t0 = core::now();
  FrameFeatures features = extractor_.extract(frame);
  const double features_ms = core::ms_since(t0);
  VroResult result = process_features(std::move(features), rng);
  result.timing.features_ms = features_ms;
  return result;
}

VroResult VisualRangeOdometry::process_features(FrameFeatures features, core::RandomSource& rng) {
  if (current_is_next_) {  // SPEC §2.1: the previous frame's features are kept
    previous_ = std::move(current_);
    has_previous_ = true;
  }
  VroResult result;
  current_ = std::move(features);
  result.keypoints = current_.keypoints.size();

  const bool usable = current_.keypoints.size() >= config_.ransac.min_inliers;
  const bool frozen = usable && has_previous_ && same_features(current_, previous_);
  // A frame without enough keypoints or a frozen one does not replace the reference (see
  // the header).
  current_is_next_ = (usable && !frozen) || !has_previous_;
  if (!has_previous_) {
    return failure(VroStatus::first_frame, result);
  }
  if (!usable) {
    return failure(VroStatus::too_few_keypoints, result);
  }
  if (frozen) {
    return failure(VroStatus::frozen_frame, result);
  }

  VroResult fitted = match_and_fit(config_.matching, rng, result);
  if (retryable(fitted) && config_.retry_ratio > config_.matching.ratio) {
    MatchConfig relaxed = config_.matching;
    relaxed.ratio = config_.retry_ratio;
    fitted = after(fitted, match_and_fit(relaxed, rng, result));
    fitted.retried = true;
  }
  if (retryable(fitted) && config_.guided_retry && current_.camera) {
    // The last good motion first (constant velocity), then no motion.
    std::vector<std::pair<GuidedPrior, core::Pose>> priors;
    if (has_last_motion_) {
      priors.emplace_back(GuidedPrior::constant_velocity, last_motion_);
    }
    priors.emplace_back(GuidedPrior::identity, core::Pose{});
    for (const auto& [prior, T_prev_cur] : priors) {
      const bool retried = fitted.retried;
      fitted = after(fitted, guided_match_and_fit(T_prev_cur, rng, result));
      fitted.retried = retried;
      fitted.guided = prior;
      if (fitted.ok()) {
        break;
      }
    }
  }
  return with_failure_motion(std::move(fitted));
}

VroResult VisualRangeOdometry::with_failure_motion(VroResult result) {
  if (result.ok()) {
    last_motion_ = result.T_prev_cur;
    has_last_motion_ = true;
  } else if (config_.failure_motion == FailureMotion::constant_velocity && has_last_motion_) {
    result.T_prev_cur = last_motion_;  // the frame becomes the reference, having moved on
  }
  return result;
}

VroResult VisualRangeOdometry::match_and_fit(const MatchConfig& matching, core::RandomSource& rng,
                                             VroResult result) const {
  // SPEC §2.3: match k−1 ↔ k.
  const auto t0 = core::now();
  const std::vector<Match> matches =
      match_descriptors(previous_.descriptors, current_.descriptors, matching);
  result.timing.matching_ms = core::ms_since(t0);
  return fit_matches(matches, rng, std::move(result));
}

VroResult VisualRangeOdometry::guided_match_and_fit(const core::Pose& T_prev_cur,
                                                    core::RandomSource& rng,
                                                    VroResult result) const {
  const camera::PinholeCamera& camera = *current_.camera;
  const auto t0 = core::now();
  const GuidedMatchConfig guided{radius_from_diagonal(camera, config_.guided_radius_fraction),
                                 config_.guided_ratio};
  const std::vector<Match> matches =
      match_guided(predict_pixels(previous_.keypoints, T_prev_cur, camera), previous_.descriptors,
                   current_.keypoints, current_.descriptors, guided);
  result.timing.matching_ms = core::ms_since(t0);
  return fit_matches(matches, rng, std::move(result));
}

VroResult VisualRangeOdometry::fit_matches(const std::vector<Match>& matches,
                                           core::RandomSource& rng, VroResult result) const {
  result.matches = matches.size();
  result.descriptor_matches = matches;
  if (matches.size() < config_.ransac.min_inliers) {
    return failure(VroStatus::too_few_matches, result);
  }

  // SPEC §2.4–2.5: RANSAC for T_prev_cur, mapping current points into the previous frame.
  auto t0 = core::now();
  std::vector<Vec3> src, dst;
  src.reserve(matches.size());
  dst.reserve(matches.size());
  for (const Match& m : matches) {
    src.push_back(current_.keypoints[m.current].p_cam);
    dst.push_back(previous_.keypoints[m.previous].p_cam);
  }
  const RansacResult ransac = ransac_rigid_transform(src, dst, config_.ransac, rng);
  result.timing.ransac_ms = core::ms_since(t0);
  result.iterations = ransac.iterations;
  result.inliers = ransac.inliers.size();
  if (ransac.status == RansacStatus::degenerate) {
    return failure(VroStatus::degenerate, result);
  }
  if (!ransac.ok()) {
    return failure(VroStatus::too_few_inliers, result);
  }

  // The inlier pairs, with their points' covariances for the anisotropic fit.
  t0 = core::now();
  const bool anisotropic = config_.fit == VroFit::anisotropic;
  std::vector<Vec3> src_in, dst_in;
  std::vector<Mat3> src_cov, dst_cov;
  src_in.reserve(ransac.inliers.size());
  dst_in.reserve(ransac.inliers.size());
  result.inlier_matches.reserve(ransac.inliers.size());
  for (const std::size_t i : ransac.inliers) {
    const Match& m = matches[i];
    src_in.push_back(src[i]);
    dst_in.push_back(dst[i]);
    result.inlier_matches.push_back(m);
    if (anisotropic) {
      src_cov.push_back(current_.keypoints[m.current].p_cam_covariance);
      dst_cov.push_back(previous_.keypoints[m.previous].p_cam_covariance);
    }
  }
  core::Pose T_prev_cur = ransac.T_dst_src;
  if (anisotropic) {
    const auto refined = refine_rigid_transform(src_in, dst_in, src_cov, dst_cov, T_prev_cur);
    if (!refined) {
      return failure(VroStatus::degenerate, result);
    }
    T_prev_cur = *refined;
  }
  result.timing.ransac_ms += core::ms_since(t0);

  // SPEC §2.6: bootstrap covariance over the inlier pairs.
  t0 = core::now();
  const auto covariance =
      bootstrap_covariance(src_in, dst_in, T_prev_cur, config_.bootstrap, rng, src_cov, dst_cov);
  result.timing.covariance_ms = core::ms_since(t0);
  if (!covariance || uninformative_covariance(*covariance, config_)) {
    return failure(VroStatus::no_covariance, result);
  }
  result.status = VroStatus::ok;
  result.T_prev_cur = T_prev_cur;
  result.covariance = *covariance;
  return result;
}

}  // namespace ekfslam::frontend
