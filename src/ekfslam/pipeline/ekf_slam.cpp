#include "ekfslam/pipeline/ekf_slam.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "ekfslam/core/chi_square.hpp"
#include "ekfslam/core/error.hpp"
#include "ekfslam/core/stopwatch.hpp"
#include "ekfslam/filter/landmark_drift.hpp"
#include "ekfslam/filter/range_update.hpp"
#include "ekfslam/filter/reference_pose.hpp"
#include "ekfslam/filter/state_operations.hpp"
#include "ekfslam/pipeline/step_from_vro.hpp"

namespace ekfslam::pipeline {
namespace {

Mat7 diagonal_pose_covariance(double sigma_t, double sigma_q) {
  Mat7 P = Mat7::Zero();
  P.diagonal() << sigma_t * sigma_t, sigma_t * sigma_t, sigma_t * sigma_t, sigma_q * sigma_q,
      sigma_q * sigma_q, sigma_q * sigma_q, sigma_q * sigma_q;
  return P;
}

std::vector<std::size_t> all_indices(std::size_t n) {
  std::vector<std::size_t> indices(n);
  for (std::size_t i = 0; i < n; ++i) {
    indices[i] = i;
  }
  return indices;
}

/// One record per feature of `state`, in state order. `icm` and `inlier_features` are the
/// step's last search and its inliers (feature indices, the first `lii_count` LIIs, the rest
/// HIIs), their indices valid in `state`: features added after the search come last.
std::vector<FeatureRecord> feature_records(const filter::EkfState& state,
                                           const core::Pose& T_world_frame,
                                           const filter::IndividualCompatibilityResult& icm,
                                           const std::vector<std::size_t>& inlier_features,
                                           std::size_t lii_count) {
  std::vector<FeatureRecord> records(state.feature_count());
  for (std::size_t i = 0; i < records.size(); ++i) {
    records[i].id = state.features[i].id;
    records[i].p_world_feature = T_world_frame.transform(state.p_world_feature(i));
  }
  for (const filter::PredictedFeature& visible : icm.predicted_visible) {
    FeatureRecord& record = records[visible.feature];
    record.status = FeatureStatus::unmatched;
    record.predicted_pixel = visible.prediction.pixel;
    record.S = visible.prediction.S;
  }
  for (const filter::IndividuallyCompatibleMatch& m : icm.matches) {
    records[m.feature].status = FeatureStatus::outlier;
  }
  for (std::size_t k = 0; k < inlier_features.size(); ++k) {
    records[inlier_features[k]].status = k < lii_count ? FeatureStatus::low_innovation_inlier
                                                       : FeatureStatus::high_innovation_inlier;
  }
  return records;
}

/// Sets mask[keypoint] for each ICM of `icm` whose feature is among `inlier_features`: the
/// keypoints the map observed at this step.
void mark_observed_keypoints(const filter::IndividualCompatibilityResult& icm,
                             const std::vector<std::size_t>& inlier_features,
                             std::vector<bool>& mask) {
  std::vector<std::size_t> inliers = inlier_features;
  std::sort(inliers.begin(), inliers.end());
  for (const filter::IndividuallyCompatibleMatch& m : icm.matches) {
    if (std::binary_search(inliers.begin(), inliers.end(), m.feature)) {
      mask[m.keypoint] = true;
    }
  }
}

}  // namespace

EkfSlamEstimator::EkfSlamEstimator(const frontend::VroConfig& vro, const EkfSlamConfig& config,
                                   const core::Pose& T_world_cam0, std::uint64_t seed,
                                   bool with_reset)
    : vro_(vro),
      config_(config),
      monitor_(config.consistency),
      keypoint_noise_(config.keypoint_noise, config.update.pixel_sigma_px),
      range_noise_(config.range_noise),
      keypoint_drift_(config.keypoint_drift, config.landmark_drift_px),
      rng_(seed),
      with_reset_(with_reset),
      T_world_cam0_(T_world_cam0) {
  filter::validate(config_.map);
  require_config(config_.update.max_iterations >= 1, "ekf.update_iterations", ">= 1",
                 static_cast<double>(config_.update.max_iterations));
  require_config(config_.update.step_tolerance >= 0.0, "ekf.update_step_tolerance", ">= 0",
                 config_.update.step_tolerance);
  require_config(
      config_.odometry_check_probability > 0.0 && config_.odometry_check_probability < 1.0,
      "ekf.odometry_check_probability", "in (0, 1)", config_.odometry_check_probability);
  odometry_gate_ = core::chi_square_quantile(config_.odometry_check_probability, 6.0);
}

StepResult EkfSlamEstimator::process(const io::Frame& frame) {
  // SPEC §4.A: visual-range odometry u_{k−1}, Q_{k−1}.
  const frontend::VroResult vro = vro_.process(frame, rng_);
  return run_step(frame.timestamp, vro, frame.camera);
}

StepResult EkfSlamEstimator::process_features(double timestamp, frontend::FrameFeatures features,
                                              const camera::PinholeCamera& camera) {
  const frontend::VroResult vro = vro_.process_features(std::move(features), rng_);  // SPEC §4.A
  return run_step(timestamp, vro, camera);
}

StepResult EkfSlamEstimator::run_step(double timestamp, const frontend::VroResult& vro,
                                      const camera::PinholeCamera& camera) {
  StepResult step = step_from_vro(timestamp, vro, vro_.current_features(), records_features());
  FilterDiagnostics diag;
  if (counts_shared_odometry()) {
    current_in_map_.assign(vro_.current_features().keypoints.size(), false);
  }
  measure_keypoint_noise(vro, camera);  // beyond the paper: R of this step (SPEC §4.B)
  measure_keypoint_drift(vro, camera);  // beyond the paper: the map's drift (filter/landmark_drift)
  diag.pixel_sigma_px = config_.update.pixel_sigma_px;
  diag.landmark_drift_px = config_.landmark_drift_px;
  measure_range_noise(vro);  // beyond the paper: the new landmarks' range σ (SPEC §6)
  diag.range_sigma_scale = range_noise_.scale();
  filter::IndividualCompatibilityResult icm;  // the step's last search (SPEC §4.B)
  std::vector<std::size_t> inliers;           // its LIIs, then its HIIs
  const auto t0 = core::now();

  if (!started_) {
    // SPEC §3: the first process starts at the first frame, whose keypoints seed the map.
    const frontend::FrameFeatures& features = vro_.current_features();
    mark_map_keypoints(
        current_in_map_,
        start_process(T_world_cam0_,
                      diagonal_pose_covariance(config_.initial_sigma_translation_m,
                                               config_.initial_sigma_rotation),
                      features, all_indices(features.keypoints.size()), camera, diag));
    started_ = true;
  } else if (vro.status == frontend::VroStatus::frozen_frame) {
    // The frame repeats the reference exactly: no new measurement (a stalled sensor, or
    // the byte-identical frames of 7-Scenes). The estimate holds and nothing is reset; the
    // next frame is matched against the reference, across this one. (The step is still
    // flagged: vro_failed, vro_status frozen_frame.)
  } else {
    if (robocentric()) {
      move_frame_to_camera();  // the state in the frame of camera k−1
    }
    const core::Pose T_world_previous = world_pose();  // x̂_{k−1|k−1}: resets start here
    const ProcessStart previous{T_world_previous, world_pose_covariance_};
    const OdometryChain odometry_previous = odometry_;  // the chain at k−1
    if (vro.failed()) {
      // SPEC §8: ekf-fr starts anew at the next good frame (unless the map is kept).
      reset_pending_ = with_reset_ && config_.reset_after_vro_failure;
    }
    if (reset_pending_ && vro.ok()) {
      inliers = reset_and_rerun(camera, vro, previous, icm, diag);
      diag.reset_reason = "vro_failure";
      reset_pending_ = false;
    } else {
      remove_obsolete_features(diag);                                     // SPEC §6
      inliers = filter_step(camera, vro, icm, diag);                      // SPEC §4.B–E
      if (with_reset_ && vro.ok() && !test_consistency(inliers, diag)) {  // SPEC §4.F, §5
        inliers = reset_and_rerun(camera, vro, previous, icm, diag);
        diag.reset_reason = "consistency";
      } else if (with_reset_ && config_.odometry_check && !agrees_with_odometry(diag)) {
        inliers = reset_to_odometry(camera, vro, odometry_previous, icm, diag);  // beyond the paper
      }
    }
    if (restart_if_unhealthy(camera, vro, T_world_previous, diag)) {  // SPEC §8
      icm = {};  // its features are gone with the old map
      inliers.clear();
    } else {
      add_new_features(camera, vro, icm, diag);  // SPEC §6
    }
  }
  if (config_.map_descriptor == MapDescriptor::latest) {
    map_descriptors_ = with_latest_descriptors(
        map_descriptors_, vro_.current_features().descriptors, icm.matches, inliers);
  }
  if (counts_shared_odometry()) {
    mark_observed_keypoints(icm, inliers, current_in_map_);
    // (A reset's rerun marked frame k−1's keypoints in reference_in_map_ for its prediction.)
    if (vro_.current_becomes_reference()) {
      reference_in_map_ = current_in_map_;  // the next step's VRO matches against this frame
    }
  }
  if (records_features()) {
    diag.features = feature_records(state_, frame_in_world(), icm, inliers, diag.liis);
  }

  diag.map_size = state_.feature_count();
  const double total_ms = core::ms_since(t0);
  // Whatever the named stages did not measure is map management and new processes.
  diag.map_ms =
      total_ms - diag.predict_match_ms - diag.ransac_ms - diag.update_ms - diag.consistency_ms;
  step.ms_per_stage.emplace_back("ekf_predict_match", diag.predict_match_ms);
  step.ms_per_stage.emplace_back("ekf_ransac", diag.ransac_ms);
  step.ms_per_stage.emplace_back("ekf_update", diag.update_ms);
  step.ms_per_stage.emplace_back("ekf_consistency", diag.consistency_ms);
  step.ms_per_stage.emplace_back("ekf_map", diag.map_ms);
  step.T_world_cam = world_pose();
  world_pose_covariance_ = world_covariance_.of(step.T_world_cam, process_pose_covariance());
  step.pose_covariance = world_pose_covariance_;
  step.filter = std::move(diag);
  return step;
}

core::Pose EkfSlamEstimator::frame_in_world() const {
  return robocentric() ? core::compose(T_world_start_, state_.origin()) : core::Pose{};
}

core::Pose EkfSlamEstimator::world_pose() const {
  return robocentric() ? core::compose(frame_in_world(), state_.T_world_cam())
                       : state_.T_world_cam();
}

Mat7 EkfSlamEstimator::process_pose_covariance() const {
  if (!robocentric()) {
    return state_.P.topLeftCorner<7, 7>();
  }
  // The camera in the process's first camera, carried into world coordinates with that
  // start exact (as a world-frame process treats it).
  const filter::PoseWithCovariance in_start = filter::camera_in_reference(state_);
  return propagate_pose_covariance(T_world_start_, Mat7::Zero(), in_start.T, in_start.P);
}

void EkfSlamEstimator::mark_map_keypoints(std::vector<bool>& mask,
                                          const std::vector<std::size_t>& keypoints) const {
  if (!counts_shared_odometry()) {
    return;
  }
  for (const std::size_t k : keypoints) {
    mask[k] = true;
  }
}

void EkfSlamEstimator::move_frame_to_camera() {
  static_cast<void>(filter::reanchor(state_));
}

std::vector<std::size_t> EkfSlamEstimator::start_process(const core::Pose& T_world_cam,
                                                         const Mat7& P_pose,
                                                         const frontend::FrameFeatures& features,
                                                         const std::vector<std::size_t>& candidates,
                                                         const camera::PinholeCamera& camera,
                                                         FilterDiagnostics& diag) {
  if (started_ && process_observer_) {
    process_observer_(current_process());  // loop closure's hook: the process that ends here
  }
  T_world_start_ = T_world_cam;
  if (robocentric()) {
    // The process's frame is its first camera; P_pose is that camera's within it.
    state_ = filter::make_robocentric_state(P_pose, state_.next_feature_id);
  } else {
    state_ = filter::make_initial_state(T_world_cam, P_pose, state_.next_feature_id);
  }
  odometry_.restart(T_world_cam, P_pose);
  map_descriptors_ =
      frontend::Descriptors(features.descriptors.kind(), features.descriptors.dimension());
  return initialize_features(features, candidates, camera, diag);
}

std::vector<std::size_t> EkfSlamEstimator::initialize_features(
    const frontend::FrameFeatures& features, const std::vector<std::size_t>& candidates,
    const camera::PinholeCamera& camera, FilterDiagnostics& diag) {
  const std::size_t wanted = filter::features_wanted(state_.feature_count(), config_.map);
  std::vector<std::size_t> added;
  if (wanted == 0 || candidates.empty()) {
    return added;
  }
  std::vector<Vec2> pixels;
  pixels.reserve(candidates.size());
  for (const std::size_t k : candidates) {
    pixels.push_back(features.keypoints[k].pixel);
  }
  const std::vector<std::size_t> chosen =
      filter::select_new_features(pixels, camera.width(), camera.height(), wanted, rng_);
  std::vector<filter::NewFeature> new_features;
  new_features.reserve(chosen.size());
  added.reserve(chosen.size());
  for (const std::size_t c : chosen) {
    const std::size_t k = candidates[c];
    const frontend::Keypoint& kp = features.keypoints[k];
    new_features.push_back({kp.p_cam, point_covariance(kp), map_descriptors_.size()});
    added.push_back(k);
    map_descriptors_.push_back(features.descriptors, k);
  }
  filter::add_features(state_, new_features);
  diag.features_added += new_features.size();
  return added;
}

void EkfSlamEstimator::remove_obsolete_features(FilterDiagnostics& diag) {
  const std::vector<std::size_t> obsolete = filter::obsolete_features(state_, config_.map);
  if (obsolete.empty()) {
    return;
  }
  std::vector<bool> keep(state_.feature_count(), true);
  for (const std::size_t i : obsolete) {
    keep[i] = false;
  }
  filter::remove_features(state_, obsolete);
  map_descriptors_.filter(keep);
  diag.features_removed += obsolete.size();
}

std::vector<std::size_t> EkfSlamEstimator::filter_step(const camera::PinholeCamera& camera,
                                                       const frontend::VroResult& vro,
                                                       filter::IndividualCompatibilityResult& icm,
                                                       FilterDiagnostics& diag) {
  if (!predict(camera, vro, diag)) {  // SPEC §4.B
    return {};
  }
  icm = search(camera, diag);  // SPEC §4.B
  if (icm.matches.size() < config_.min_icms_for_update) {
    diag.update = UpdateOutcome::too_few_icms;  // none of them can be verified: no update
    return {};
  }
  const std::vector<std::size_t> liis = find_low_innovation_inliers(camera, icm, diag);  // §4.C
  if (liis.size() < config_.min_liis_for_update) {
    diag.update = UpdateOutcome::no_consensus;  // unverified matches move nothing
    return {};
  }
  std::vector<std::size_t> inliers = update_with_liis(camera, icm, liis, diag);  // SPEC §4.D
  // With no consensus (min_liis_for_update 0 lets one through) or a failed update the HIIs
  // would be gated against the bare prior: only the literal reading of SPEC §4.E does that.
  if (diag.update == UpdateOutcome::update_failed && config_.min_liis_for_update > 0) {
    return {};
  }
  rescue_high_innovation_inliers(camera, icm, inliers, diag);  // SPEC §4.E
  if (config_.observe_range) {  // beyond the paper: filter/range_update.hpp
    const core::ScopedStageTimer timer(diag.update_ms);
    observe_inlier_ranges(icm, inliers, diag);
  }
  return record_inlier_nis(icm, inliers);  // for the consistency test (SPEC §5)
}

bool EkfSlamEstimator::predict(const camera::PinholeCamera& camera, const frontend::VroResult& vro,
                               FilterDiagnostics& diag) {
  const core::ScopedStageTimer timer(diag.predict_match_ms);
  filter::add_landmark_drift(state_, state_.T_world_cam(), config_.landmark_drift_px,
                             camera.intrinsics().fx, camera.intrinsics().fy);  // beyond the paper
  if (vro.ok() && config_.shared_odometry == SharedOdometry::inflate) {
    diag.odometry_inflation = shared_odometry_inflation(vro.inlier_matches, reference_in_map_);
  }
  if (!filter::predict(state_, vro.T_prev_cur, diag.odometry_inflation * vro.covariance)) {
    diag.update = UpdateOutcome::prediction_failed;
    return false;
  }
  if (config_.odometry_check) {
    odometry_.advance(vro.T_prev_cur, vro.covariance);  // only the check reads the chain
  }
  return true;
}

filter::IndividualCompatibilityResult EkfSlamEstimator::search(const camera::PinholeCamera& camera,
                                                               FilterDiagnostics& diag) {
  const core::ScopedStageTimer timer(diag.predict_match_ms);
  filter::IndividualCompatibilityResult icm = filter::find_individually_compatible_matches(
      state_, map_descriptors_, vro_.current_features(), camera, config_.icm, config_.update);
  // SPEC §6: every feature counts one more step out of view, and those predicted visible
  // restart their count (record_predicted_visible sets it to 0).
  for (filter::FeatureInfo& feature : state_.features) {
    feature.record_out_of_view();
  }
  for (const filter::PredictedFeature& visible : icm.predicted_visible) {
    state_.features[visible.feature].record_predicted_visible();
  }
  diag.predicted_visible = icm.predicted_visible.size();
  diag.icms = icm.matches.size();
  return icm;
}

std::vector<std::size_t> EkfSlamEstimator::find_low_innovation_inliers(
    const camera::PinholeCamera& camera, const filter::IndividualCompatibilityResult& icm,
    FilterDiagnostics& diag) {
  const core::ScopedStageTimer timer(diag.ransac_ms);
  filter::FilterRansacResult ransac = filter::find_low_innovation_inliers(
      state_, icm.matches, camera, config_.ransac, config_.update, rng_);
  diag.hypotheses = ransac.hypotheses;
  return std::move(ransac.low_innovation_inliers);
}

std::vector<std::size_t> EkfSlamEstimator::update_with_liis(
    const camera::PinholeCamera& camera, const filter::IndividualCompatibilityResult& icm,
    const std::vector<std::size_t>& liis, FilterDiagnostics& diag) {
  const core::ScopedStageTimer timer(diag.update_ms);
  std::vector<filter::Observation> observations;
  filter::to_observations(icm.matches, liis, observations);
  const filter::UpdateResult result = filter::update(state_, observations, camera, config_.update);
  if (!result.ok()) {
    diag.update = UpdateOutcome::update_failed;
    return {};
  }
  count_update_iterations(result, diag);
  diag.update = UpdateOutcome::updated;
  diag.liis = liis.size();
  return liis;
}

void EkfSlamEstimator::rescue_high_innovation_inliers(
    const camera::PinholeCamera& camera, const filter::IndividualCompatibilityResult& icm,
    std::vector<std::size_t>& inliers, FilterDiagnostics& diag) {
  const core::ScopedStageTimer timer(diag.update_ms);
  const std::vector<std::size_t> hii = filter::find_high_innovation_inliers(
      state_, icm.matches, inliers, camera, config_.ransac, config_.update);
  std::vector<filter::Observation> observations;
  filter::to_observations(icm.matches, hii, observations);
  if (hii.empty()) {
    return;
  }
  const filter::UpdateResult result = filter::update(state_, observations, camera, config_.update);
  if (result.ok()) {
    inliers.insert(inliers.end(), hii.begin(), hii.end());
    diag.hiis = hii.size();
    count_update_iterations(result, diag);
  }
}

void EkfSlamEstimator::count_update_iterations(const filter::UpdateResult& result,
                                               FilterDiagnostics& diag) const {
  if (config_.update.max_iterations > 1) {  // beyond the paper: the iterated update
    diag.update_iterations += result.iterations;
  }
}

void EkfSlamEstimator::measure_keypoint_noise(const frontend::VroResult& vro,
                                              const camera::PinholeCamera& camera) {
  if (!config_.keypoint_noise.enabled) {
    return;
  }
  if (vro.ok()) {
    keypoint_noise_.add(
        frontend::reprojection_residuals_sq(vro_.previous_features(), vro_.current_features(),
                                            vro.descriptor_matches, vro.T_prev_cur, camera));
  }
  // R only: a new landmark's covariance keeps the configured point noise (docs/method.md).
  config_.update.pixel_sigma_px = keypoint_noise_.sigma_px();
}

void EkfSlamEstimator::measure_keypoint_drift(const frontend::VroResult& vro,
                                              const camera::PinholeCamera& camera) {
  if (!config_.keypoint_drift.enabled) {
    return;
  }
  if (vro.ok()) {
    keypoint_drift_.add(vro_.previous_features(), vro_.current_features(), vro.descriptor_matches,
                        vro.T_prev_cur, camera);
  }
  config_.landmark_drift_px = keypoint_drift_.sigma_px();
  if (config_.keypoint_noise.enabled) {
    // R's σ is measured from lag-1 residuals, which hold one step of drift as well
    // (2σ_w² + σ_d²). The filter models the drift apart, so R keeps the white part σ_w².
    const double s = keypoint_noise_.sigma_px();
    const double d = config_.landmark_drift_px;
    const double floor = config_.keypoint_noise.min_sigma_px;
    config_.update.pixel_sigma_px = std::sqrt(std::max(s * s - 0.5 * d * d, floor * floor));
  }
}

void EkfSlamEstimator::measure_range_noise(const frontend::VroResult& vro) {
  if (config_.range_noise.enabled && vro.ok()) {
    range_noise_.add(frontend::ray_residuals_sq(vro_.previous_features(), vro_.current_features(),
                                                vro.descriptor_matches, vro.T_prev_cur));
  }
}

Mat3 EkfSlamEstimator::point_covariance(const frontend::Keypoint& keypoint) const {
  if (!config_.range_noise.enabled) {
    return keypoint.p_cam_covariance;
  }
  return frontend::with_ray_noise_scaled(keypoint.p_cam_covariance, keypoint.p_cam,
                                         range_noise_.scale());
}

std::vector<std::size_t> EkfSlamEstimator::record_inlier_nis(
    const filter::IndividualCompatibilityResult& icm, const std::vector<std::size_t>& inliers) {
  std::vector<std::size_t> inlier_features;
  inlier_features.reserve(inliers.size());
  for (const std::size_t i : inliers) {
    const filter::IndividuallyCompatibleMatch& m = icm.matches[i];
    state_.features[m.feature].record_inlier(m.prior_nis);
    inlier_features.push_back(m.feature);
  }
  return inlier_features;
}

void EkfSlamEstimator::observe_inlier_ranges(const filter::IndividualCompatibilityResult& icm,
                                             const std::vector<std::size_t>& inliers,
                                             FilterDiagnostics& diag) {
  const frontend::FrameFeatures& frame = vro_.current_features();
  std::vector<filter::RangeObservation> ranges;
  ranges.reserve(inliers.size());
  for (const std::size_t i : inliers) {
    const filter::IndividuallyCompatibleMatch& m = icm.matches[i];
    const frontend::Keypoint& kp = frame.keypoints[m.keypoint];
    if (const auto range = filter::range_of_point(m.feature, kp.p_cam, point_covariance(kp))) {
      ranges.push_back(*range);
    }
  }
  const filter::RangeUpdateResult result =
      filter::range_update(state_, ranges, config_.range_gate_probability);
  if (result.ok()) {
    diag.range_updates += result.used;
    diag.range_rejected += result.rejected;
    diag.range_nis_sum += result.nis_sum;
  }
}

bool EkfSlamEstimator::agrees_with_odometry(FilterDiagnostics& diag) const {
  diag.odometry_d2 = odometry_.squared_distance(world_pose(), process_pose_covariance());
  return diag.odometry_d2 < odometry_gate_;
}

std::vector<std::size_t> EkfSlamEstimator::reset_to_odometry(
    const camera::PinholeCamera& camera, const frontend::VroResult& vro,
    const OdometryChain& odometry_previous, filter::IndividualCompatibilityResult& icm,
    FilterDiagnostics& diag) {
  // The map moved the pose further than the odometry supports: the new process starts where
  // the odometry puts step k−1.
  const ProcessStart start{
      odometry_previous.pose(),
      world_covariance_.of(odometry_previous.pose(), odometry_previous.covariance())};
  std::vector<std::size_t> inliers;
  if (vro.ok()) {
    inliers = reset_and_rerun(camera, vro, start, icm, diag);
  } else {
    hold_at(camera, start, vro, diag);
    icm = {};
  }
  diag.reset_reason = "odometry";
  return inliers;
}

void EkfSlamEstimator::hold_at(const camera::PinholeCamera& camera, const ProcessStart& start,
                               const frontend::VroResult& vro, FilterDiagnostics& diag) {
  diag.features_removed += state_.feature_count();
  world_covariance_.anchor(start.T_world_cam, start.world_covariance);
  // No candidates: no features, nothing marked.
  static_cast<void>(
      start_process(start.T_world_cam, vro.covariance, vro_.current_features(), {}, camera, diag));
  diag.reset = true;
}

bool EkfSlamEstimator::test_consistency(const std::vector<std::size_t>& inlier_features,
                                        FilterDiagnostics& diag) {
  const core::ScopedStageTimer timer(diag.consistency_ms);
  const filter::ConsistencyResult result = monitor_.test(state_, inlier_features);
  diag.tested = result.tested;
  diag.stable_features = result.stable;
  diag.pass_ratio = result.pass_ratio;
  diag.failure_p_value = result.failure_p_value;
  diag.stable_nis.clear();
  for (const filter::StableFeatureNis& f : result.features) {
    diag.stable_nis.push_back(f.mean_nis);
  }
  return result.consistent;
}

std::vector<std::size_t> EkfSlamEstimator::reset_and_rerun(
    const camera::PinholeCamera& camera, const frontend::VroResult& vro, const ProcessStart& start,
    filter::IndividualCompatibilityResult& icm, FilterDiagnostics& diag) {
  // SPEC §5: a new process from x̂_{k−1|k−1}: the pose is kept, P holds the VRO pose-change
  // variances between k−1 and k, the map is re-initialized from frame k−1's VRO inliers.
  Mat7 P_pose = Mat7::Zero();
  P_pose.diagonal() = vro.covariance.diagonal();
  std::vector<std::size_t> candidates;
  candidates.reserve(vro.inlier_matches.size());
  for (const frontend::Match& m : vro.inlier_matches) {
    candidates.push_back(m.previous);
  }
  const FilterDiagnostics before = diag;
  diag = FilterDiagnostics{};
  diag.tested = before.tested;
  diag.stable_features = before.stable_features;
  diag.pass_ratio = before.pass_ratio;
  diag.failure_p_value = before.failure_p_value;
  diag.stable_nis = before.stable_nis;
  diag.pixel_sigma_px = before.pixel_sigma_px;
  diag.landmark_drift_px = before.landmark_drift_px;
  diag.features_removed = before.features_removed + state_.feature_count();  // the old map
  diag.predict_match_ms = before.predict_match_ms;  // the first pass's time counts too
  diag.ransac_ms = before.ransac_ms;
  diag.update_ms = before.update_ms;
  diag.consistency_ms = before.consistency_ms;
  world_covariance_.anchor(start.T_world_cam, start.world_covariance);
  // The new map's points are keypoints of frame k−1, VRO's reference of step k.
  if (counts_shared_odometry()) {
    reference_in_map_.assign(vro_.previous_features().keypoints.size(), false);
  }
  mark_map_keypoints(
      reference_in_map_,
      start_process(start.T_world_cam, P_pose, vro_.previous_features(), candidates, camera, diag));
  diag.reset = true;
  return filter_step(camera, vro, icm, diag);  // step k again, in the new process
}

bool EkfSlamEstimator::restart_if_unhealthy(const camera::PinholeCamera& camera,
                                            const frontend::VroResult& vro,
                                            const core::Pose& T_world_previous,
                                            FilterDiagnostics& diag) {
  const bool finite = state_.x.allFinite() && state_.P.allFinite();
  const filter::CovarianceHealth health =
      finite ? filter::check_covariance(state_) : filter::CovarianceHealth{};
  if (finite && health.ok()) {
    diag.covariance_repaired = health.symmetrized;
    return false;
  }
  // A covariance that is not positive definite or a NaN anywhere: start a new process at
  // the dead-reckoned pose rather than let it reach the output (SPEC §8).
  const core::Pose T = core::compose(T_world_previous, vro.T_prev_cur);
  Mat7 P_pose = Mat7::Zero();
  P_pose.diagonal() = vro.covariance.diagonal();
  std::vector<std::size_t> candidates;
  for (const frontend::Match& m : vro.inlier_matches) {
    candidates.push_back(m.current);
  }
  world_covariance_.anchor(T_world_previous, world_pose_covariance_);
  mark_map_keypoints(current_in_map_,
                     start_process(T, P_pose, vro_.current_features(), candidates, camera, diag));
  diag.reset = true;
  diag.reset_reason = finite ? "covariance" : "non_finite";
  return true;
}

void EkfSlamEstimator::add_new_features(const camera::PinholeCamera& camera,
                                        const frontend::VroResult& vro,
                                        const filter::IndividualCompatibilityResult& icm,
                                        FilterDiagnostics& diag) {
  std::vector<bool> in_map(vro_.current_features().keypoints.size(), false);
  for (const filter::IndividuallyCompatibleMatch& m : icm.matches) {
    in_map[m.keypoint] = true;
  }
  std::vector<std::size_t> candidates;
  for (const frontend::Match& m : vro.inlier_matches) {
    if (!in_map[m.current]) {
      candidates.push_back(m.current);
    }
  }
  mark_map_keypoints(current_in_map_,
                     initialize_features(vro_.current_features(), candidates, camera, diag));
}

}  // namespace ekfslam::pipeline
