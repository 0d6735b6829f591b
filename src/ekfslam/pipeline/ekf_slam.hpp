#pragma once
// `ekf` and `ekf-fr`: EKF-SLAM fed by visual-range odometry (SPEC §3–§6). One step is the
// six stages of the paper's Fig. 2 (SPEC §4 A–F); `ekf-fr` adds the consistency test and
// the filter reset (SPEC §5), `ekf` never resets.

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "ekfslam/core/random.hpp"
#include "ekfslam/filter/consistency_monitor.hpp"
#include "ekfslam/filter/covariance_health.hpp"
#include "ekfslam/filter/ekf_state.hpp"
#include "ekfslam/filter/ekf_update.hpp"
#include "ekfslam/filter/filter_ransac.hpp"
#include "ekfslam/filter/individual_compatibility.hpp"
#include "ekfslam/filter/map_management.hpp"
#include "ekfslam/frontend/keypoint_drift.hpp"
#include "ekfslam/frontend/keypoint_noise.hpp"
#include "ekfslam/frontend/range_noise.hpp"
#include "ekfslam/frontend/visual_range_odometry.hpp"
#include "ekfslam/pipeline/estimator.hpp"
#include "ekfslam/pipeline/filter_process.hpp"
#include "ekfslam/pipeline/map_descriptor.hpp"
#include "ekfslam/pipeline/map_features.hpp"
#include "ekfslam/pipeline/odometry_check.hpp"
#include "ekfslam/pipeline/shared_odometry.hpp"
#include "ekfslam/pipeline/world_pose_covariance.hpp"

namespace ekfslam::pipeline {

/// The frame the filter's state is expressed in (docs/method.md, "robocentric frame").
enum class FilterFrame {
  world,        ///< SPEC §3: the pose and the features in the world frame
  robocentric,  ///< [extension] re-anchored at the camera of step k−1 before every step
};

struct EkfSlamConfig {
  /// R's σ (ekf.pixel_sigma_px) and, beyond the paper, the iterated update
  /// (ekf.update_iterations, ekf.update_step_tolerance; 1 iteration = SPEC §4.D–E's EKF
  /// update), used by both partial updates.
  filter::UpdateConfig update;
  filter::IndividualCompatibilityConfig icm;
  filter::FilterRansacConfig ransac;
  filter::ConsistencyConfig consistency;
  filter::MapManagementConfig map;
  /// [extension] R's pixel σ measured online from VRO's descriptor matches
  /// (frontend/keypoint_noise.hpp; update.pixel_sigma_px is its starting value). A new
  /// landmark's covariance keeps the configured point noise (docs/method.md: measured both
  /// ways). enabled false keeps the paper's fixed σ.
  frontend::KeypointNoiseConfig keypoint_noise;
  /// [extension] The noise along a new landmark's ray (its range σ) scaled by the ratio
  /// measured online from VRO's descriptor matches (frontend/range_noise.hpp); enabled false
  /// keeps the configured point noise (the paper's).
  frontend::RangeNoiseConfig range_noise;
  /// Beyond the paper (filter/range_update.hpp): after the pixel updates, observe every
  /// inlier's range in the current frame as well, gated at χ²₁(range_gate_probability).
  bool observe_range = false;
  double range_gate_probability = 0.99;
  /// [choice] A step whose search finds fewer ICMs does not update the filter (SPEC §4.C–E
  /// skipped): no 3-point hypothesis can verify them, and after a VRO failure their search
  /// regions span the image. 0 keeps SPEC §4.E's literal reading (every ICM gated as an HII
  /// against the prior).
  std::size_t min_icms_for_update = 3;
  /// [choice] No update from unverified matches (docs/method.md): a step whose in-filter
  /// RANSAC finds fewer LIIs — its 3-point sample and too few other ICMs that agree with it —
  /// is prediction only, and the HII rescue (SPEC §4.E) runs only after partial update 1
  /// with such a consensus, never against the bare prior. 0 keeps SPEC §4.D–E's literal
  /// reading (every ICM gated as an HII against the prior when RANSAC finds nothing).
  std::size_t min_liis_for_update = 5;
  /// [extension] ekf-fr's self-check against its odometry (odometry_check.hpp): after the
  /// step, when the pose and the VRO chain since the process started disagree beyond
  /// χ²₆(odometry_check_probability) of their joint covariance, the filter is reset at the
  /// chain's pose (reset_reason "odometry"). Off by default: on 7-Scenes VRO's covariance is
  /// overconfident and the check replaced the filter's better pose by VRO's
  /// (docs/method.md); false keeps the paper's NIS test alone.
  bool odometry_check = false;
  double odometry_check_probability = 0.999;
  /// [SPEC §8] ekf-fr starts a new process at the first good frame after a VRO failure.
  /// false (beyond the paper): the map is kept through the failure, and the NIS test alone
  /// decides (docs/method.md, "Keeping the map through an odometry failure").
  bool reset_after_vro_failure = true;
  /// [extension] world keeps SPEC §3's world-frame state (config/paper.yaml); robocentric,
  /// the default (measured better, docs/method.md), re-expresses the state in the frame of
  /// the previous camera before every step (filter::reanchor), so that the observation model
  /// is linearized where the pose is nearly exact and the unobservable world pose gains no
  /// spurious information; the world pose and its covariance come from the state's origin
  /// block (filter/ekf_state.hpp).
  FilterFrame frame = FilterFrame::robocentric;
  /// [extension] The information the prediction shares with the map (shared_odometry.hpp):
  /// ignore keeps SPEC §4.B's Q = VRO's covariance; inflate scales it by n / max(n − m, 3),
  /// m of VRO's n inliers being keypoints of frame k−1 the map used.
  SharedOdometry shared_odometry = SharedOdometry::ignore;
  /// [extension] The descriptor a map feature is searched by (map_descriptor.hpp): first
  /// keeps SPEC §4.B's descriptor from the feature's initialization; latest takes the
  /// descriptor of its last inlier observation, so the stored appearance follows the track.
  MapDescriptor map_descriptor = MapDescriptor::first;
  /// [extension] The keypoints' drift along a track (filter/landmark_drift.hpp): before each
  /// prediction every feature random-walks by this many pixels seen from camera k−1. 0 keeps
  /// SPEC §1's fixed world points.
  double landmark_drift_px = 0.0;
  /// [extension] σ_d measured online from VRO's three-frame tracks
  /// (frontend/keypoint_drift.hpp; landmark_drift_px is its starting value); enabled false
  /// keeps landmark_drift_px.
  frontend::KeypointDriftConfig keypoint_drift;
  /// σ of the first pose (the reference frame: known up to these floors).
  double initial_sigma_translation_m = 1e-3;
  double initial_sigma_rotation = 1e-4;
};

class EkfSlamEstimator : public Estimator {
 public:
  /// `with_reset` selects ekf-fr (consistency test and reset) over ekf.
  EkfSlamEstimator(const frontend::VroConfig& vro, const EkfSlamConfig& config,
                   const core::Pose& T_world_cam0, std::uint64_t seed, bool with_reset);

  std::string name() const override { return with_reset_ ? "ekf-fr" : "ekf"; }
  StepResult process(const io::Frame& frame) override;
  std::vector<MapFeature> map() const override { return map_features(state_, frame_in_world()); }

  /// The same step for features extracted elsewhere (the feature-level simulation,
  /// sim/feature_simulation.hpp), observed by `camera` at `timestamp`: process(frame) is
  /// this with the frame's extracted features. The whole filter path runs as for a frame.
  StepResult process_features(double timestamp, frontend::FrameFeatures features,
                              const camera::PinholeCamera& camera);

  /// Loop closure's hook (filter_process.hpp, docs/loop_closure.md): `observer` receives
  /// each filter process as it ends, just before the next one starts.
  void set_process_observer(FilterProcessObserver observer) {
    process_observer_ = std::move(observer);
  }
  /// The filter process running now (filter_process.cpp).
  FilterProcess current_process() const;
  /// The features of the frame the last step processed (VRO's current frame): what loop
  /// closure keeps of a keyframe.
  const frontend::FrameFeatures& current_features() const { return vro_.current_features(); }

 private:
  /// Where a new process starts (a reset): a pose and its world covariance.
  struct ProcessStart {
    core::Pose T_world_cam;
    Mat7 world_covariance;
  };

  bool robocentric() const { return config_.frame == FilterFrame::robocentric; }
  // SharedOdometry::inflate needs to know which keypoints the map used; ignore skips the
  // bookkeeping (current_in_map_ and reference_in_map_ stay empty).
  bool counts_shared_odometry() const { return config_.shared_odometry == SharedOdometry::inflate; }
  // Sets mask[k] for each of `keypoints` when counts_shared_odometry().
  void mark_map_keypoints(std::vector<bool>& mask, const std::vector<std::size_t>& keypoints) const;
  // The camera in the world, and its covariance within the current process (world
  // coordinates [r, q]): the state's pose itself in the world frame; composed with the
  // origin and the process start when robocentric.
  core::Pose world_pose() const;
  Mat7 process_pose_covariance() const;
  // The state's frame in the world (the identity for a world-frame state).
  core::Pose frame_in_world() const;
  // Robocentric: the filter's frame moves to the current camera (filter::reanchor).
  void move_frame_to_camera();
  // SPEC §3, §5: a new filter process at T_world_cam with pose covariance P_pose, its map
  // initialized from `features` (the keypoints listed in `candidates`); returns the
  // keypoints the new features were made from.
  [[nodiscard]] std::vector<std::size_t> start_process(const core::Pose& T_world_cam,
                                                       const Mat7& P_pose,
                                                       const frontend::FrameFeatures& features,
                                                       const std::vector<std::size_t>& candidates,
                                                       const camera::PinholeCamera& camera,
                                                       FilterDiagnostics& diag);
  // SPEC §6: up to the target map size from `candidates`, by the centre-weighted roulette;
  // returns the keypoints (indices into `features`) the new features were made from.
  [[nodiscard]] std::vector<std::size_t> initialize_features(
      const frontend::FrameFeatures& features, const std::vector<std::size_t>& candidates,
      const camera::PinholeCamera& camera, FilterDiagnostics& diag);
  // SPEC §6: obsolete features out.
  void remove_obsolete_features(FilterDiagnostics& diag);
  // SPEC §4.A–F and §6 once VRO has run on the step's features.
  StepResult run_step(double timestamp, const frontend::VroResult& vro,
                      const camera::PinholeCamera& camera);
  // SPEC §4.B–E on the current state; returns the features that were inliers: the
  // diag.liis LIIs first, then the HIIs.
  std::vector<std::size_t> filter_step(const camera::PinholeCamera& camera,
                                       const frontend::VroResult& vro,
                                       filter::IndividualCompatibilityResult& icm,
                                       FilterDiagnostics& diag);
  // The stages of filter_step, each timed into its diag field and reporting its outcome in
  // diag.update. SPEC §4.B: the prediction with u_{k−1}, Q_{k−1} (after the features' drift,
  // ekf.landmark_drift_px); false when they are not finite (the step is then skipped).
  [[nodiscard]] bool predict(const camera::PinholeCamera& camera, const frontend::VroResult& vro,
                             FilterDiagnostics& diag);
  // SPEC §4.B: the individually compatible matches, and the features' view counts (§6).
  [[nodiscard]] filter::IndividualCompatibilityResult search(const camera::PinholeCamera& camera,
                                                             FilterDiagnostics& diag);
  // SPEC §4.C: the in-filter RANSAC's low-innovation inliers (indices into icm.matches).
  [[nodiscard]] std::vector<std::size_t> find_low_innovation_inliers(
      const camera::PinholeCamera& camera, const filter::IndividualCompatibilityResult& icm,
      FilterDiagnostics& diag);
  // SPEC §4.D: partial update 1; the LIIs when it succeeded (diag.update updated), none when
  // it failed (update_failed).
  [[nodiscard]] std::vector<std::size_t> update_with_liis(
      const camera::PinholeCamera& camera, const filter::IndividualCompatibilityResult& icm,
      const std::vector<std::size_t>& liis, FilterDiagnostics& diag);
  // SPEC §4.E: the high-innovation inliers against the state after update 1, and partial
  // update 2 with them; appended to `inliers` when it succeeded.
  void rescue_high_innovation_inliers(const camera::PinholeCamera& camera,
                                      const filter::IndividualCompatibilityResult& icm,
                                      std::vector<std::size_t>& inliers, FilterDiagnostics& diag);
  // Beyond the paper (ekf.update_iterations > 1): a partial update's linearizations into
  // diag.update_iterations.
  void count_update_iterations(const filter::UpdateResult& result, FilterDiagnostics& diag) const;
  // Beyond the paper: VRO's residuals into the keypoint-noise estimate, which sets R for
  // this step.
  void measure_keypoint_noise(const frontend::VroResult& vro, const camera::PinholeCamera& camera);
  // Beyond the paper: the drift σ_d of this step (frontend/keypoint_drift.hpp).
  void measure_keypoint_drift(const frontend::VroResult& vro, const camera::PinholeCamera& camera);
  // Beyond the paper: the range noise's scale of this step (frontend/range_noise.hpp).
  void measure_range_noise(const frontend::VroResult& vro);
  // A keypoint's point covariance with the measured range noise.
  Mat3 point_covariance(const frontend::Keypoint& keypoint) const;
  // SPEC §5: each inlier's prior NIS into its feature's record; the inliers' feature indices.
  [[nodiscard]] std::vector<std::size_t> record_inlier_nis(
      const filter::IndividualCompatibilityResult& icm, const std::vector<std::size_t>& inliers);
  // Beyond the paper: the range update of the step's inliers (indices into icm.matches).
  void observe_inlier_ranges(const filter::IndividualCompatibilityResult& icm,
                             const std::vector<std::size_t>& inliers, FilterDiagnostics& diag);
  // Beyond the paper: whether the pose agrees with the process's VRO chain.
  bool agrees_with_odometry(FilterDiagnostics& diag) const;
  // The odometry check failed at step k: a new process at the chain's pose of step k−1
  // (`odometry_previous`), then step k again (or hold_at() when VRO failed); its inliers.
  std::vector<std::size_t> reset_to_odometry(const camera::PinholeCamera& camera,
                                             const frontend::VroResult& vro,
                                             const OdometryChain& odometry_previous,
                                             filter::IndividualCompatibilityResult& icm,
                                             FilterDiagnostics& diag);
  // A VRO failure whose update the odometry check rejects: a new process at `start`, no
  // map (the next good frame resets from there).
  void hold_at(const camera::PinholeCamera& camera, const ProcessStart& start,
               const frontend::VroResult& vro, FilterDiagnostics& diag);
  // SPEC §5: the consistency test of the step's inliers; false = reset.
  bool test_consistency(const std::vector<std::size_t>& inlier_features, FilterDiagnostics& diag);
  // SPEC §5 reset: a new process from step k−1 (`start`: x̂_{k−1|k−1}, or the odometry's
  // pose at k−1), then step k again; returns its inliers.
  std::vector<std::size_t> reset_and_rerun(const camera::PinholeCamera& camera,
                                           const frontend::VroResult& vro,
                                           const ProcessStart& start,
                                           filter::IndividualCompatibilityResult& icm,
                                           FilterDiagnostics& diag);
  // SPEC §8: a covariance that is not positive definite or a NaN forces a new process at
  // the dead-reckoned pose, its map from frame k; returns whether it did.
  bool restart_if_unhealthy(const camera::PinholeCamera& camera, const frontend::VroResult& vro,
                            const core::Pose& T_world_previous, FilterDiagnostics& diag);
  // SPEC §6: new features from the VRO inliers of frame k not already in the map.
  void add_new_features(const camera::PinholeCamera& camera, const frontend::VroResult& vro,
                        const filter::IndividualCompatibilityResult& icm, FilterDiagnostics& diag);

  frontend::VisualRangeOdometry vro_;
  EkfSlamConfig config_;
  filter::ConsistencyMonitor monitor_;
  frontend::KeypointNoiseEstimator keypoint_noise_;  ///< sets config_.update.pixel_sigma_px
  frontend::RangeNoiseEstimator range_noise_;
  frontend::KeypointDriftEstimator keypoint_drift_;  ///< sets config_.landmark_drift_px
  core::RandomSource rng_;
  bool with_reset_;
  core::Pose T_world_cam0_;
  bool started_ = false;
  bool reset_pending_ = false;  ///< a VRO failure: ekf-fr starts anew at the next good frame
  filter::EkfState state_;
  /// Where the current process started: its first camera in the world (robocentric: the
  /// state's origin is relative to it).
  core::Pose T_world_start_;
  frontend::Descriptors map_descriptors_;  ///< row i describes state_.features[i]
  /// The keypoints of the current frame / of VRO's reference frame that the map used (an
  /// inlier's observation or a new feature's point): SharedOdometry::inflate's m (empty
  /// with ignore).
  std::vector<bool> current_in_map_;
  std::vector<bool> reference_in_map_;
  /// The current process's anchor (reset: x̂_{k−1|k−1}) and the world covariance of the last
  /// reported pose: StepResult::pose_covariance carries the drift before the last reset.
  WorldPoseCovariance world_covariance_;
  Mat7 world_pose_covariance_ = Mat7::Zero();
  OdometryChain odometry_;      ///< VRO since the current process started
  double odometry_gate_ = 0.0;  ///< χ²₆(odometry_check_probability)

  // Loop closure's hook (filter_process.hpp).
  FilterProcessObserver process_observer_;  ///< or none
};

}  // namespace ekfslam::pipeline
