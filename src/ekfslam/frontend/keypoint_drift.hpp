#pragma once
// The keypoints' drift along a track, measured online from VRO's matches over three frames
// (beyond the paper, off by default; docs/method.md, "The keypoints' drift", and
// docs/consistency.md, "The drift measured on the sequence").
//
// The filter's drift model (filter/landmark_drift.hpp, ekf.landmark_drift_px) lets a keypoint
// re-detected frame after frame random-walk by σ_d pixels per step, on top of its white
// detection noise σ_w. Under that model, a keypoint tracked through frames k−2, k−1, k by two
// consecutive descriptor matches (a ↔ b, b ↔ c) gives the reprojection residuals
//   lag 1:  b − π(T_ab⁻¹ p_a),  c − π(T_bc⁻¹ p_b)   variance 2σ_w² + σ_d² per axis,
//   lag 2:  c − π(T_ac⁻¹ p_a)                        variance 2σ_w² + 2σ_d² per axis,
// so σ_d² = v₂ − v₁ does not depend on σ_w. The three motions are refitted on the step's
// tracks only (anisotropic_fit.hpp, from VRO's motions), so that both lags are residuals of a
// fit to the same points: VRO's own motions are fitted to more pairs at lag 1 and their two
// errors add up at lag 2, which would read as drift. Each residual is scaled by 2n / (2n − 6)
// for the six parameters a fit to n tracks absorbs. A track is used when both its lag-1
// residuals under VRO's motions are below χ²₂(0.9999) / χ²₂(0.5) times the step's median
// (a wrong match in either link is then left out of all three). v₁ and v₂ are the robust
// variances of the last `window` tracks (residual_window.hpp), and σ_d² is the difference's
// lower confidence bound, v₂ − v₁ − 2 SE (see keypoint_drift.cpp), so that the noise of the
// difference does not read as drift. The estimate depends on the frames and VRO's motions
// only, never on the filter's map.
//
// With `remove_shared`, the residuals are those of differences between neighbouring tracks:
// each track is paired with its nearest one in frame k (greedily, nearest pairs first, each
// track in one pair), and the pair's residual vectors are subtracted. A part of the drift
// that neighbouring keypoints share (a smooth field over the image: on 7-Scenes most of it)
// cancels, and so does not read as the landmarks' drift; the white and the independent parts
// double, so σ_d² = (v₂ − v₁) / 2.

#include <cstddef>
#include <span>
#include <vector>

#include "ekfslam/camera/pinhole_camera.hpp"
#include "ekfslam/core/pose.hpp"
#include "ekfslam/frontend/features.hpp"
#include "ekfslam/frontend/residual_window.hpp"

namespace ekfslam::frontend {

struct KeypointDriftConfig {
  bool enabled = false;             ///< false: σ_d stays the configured one (the paper: 0)
  std::size_t window = 2000;        ///< three-frame tracks the variances are taken over
  std::size_t min_residuals = 300;  ///< before this many tracks, the configured σ_d holds
  std::size_t min_tracks = 12;      ///< fewer tracks in a step: the step is not used
  double max_sigma_px = 2.0;
  bool remove_shared = true;  ///< true: from differences of neighbouring tracks (above)
};

/// Throws ConfigError naming the field when a value is out of range.
void validate(const KeypointDriftConfig& config);

/// The squared residuals of one step's three-frame tracks (see above), after the refits and
/// the 2n / (2n − 6) scaling: `lag1` holds two per track (per pair of neighbouring tracks
/// with `remove_shared`), `lag2` one.
struct TrackResiduals {
  std::vector<double> lag1;
  std::vector<double> lag2;
};

/// One keypoint tracked through frames k−2 (a), k−1 (b) and k (c).
struct Track {
  std::size_t a = 0;
  std::size_t b = 0;
  std::size_t c = 0;
};

/// The residuals of `tracks` (indices into a, b, c) with the motions T_ab (pose of frame b in
/// frame a) and T_bc, as described above; empty when fewer than `min_tracks` survive the gate
/// or a refit fails. Throws std::invalid_argument for an index out of range.
TrackResiduals three_frame_residuals(std::span<const Keypoint> a, std::span<const Keypoint> b,
                                     std::span<const Keypoint> c, std::span<const Track> tracks,
                                     const core::Pose& T_ab, const core::Pose& T_bc,
                                     const camera::PinholeCamera& camera, std::size_t min_tracks,
                                     bool remove_shared);

class KeypointDriftEstimator {
 public:
  /// `initial_sigma_px` (≥ 0) holds until min_residuals tracks are in. Throws ConfigError on
  /// an invalid configuration or a negative initial σ.
  KeypointDriftEstimator(const KeypointDriftConfig& config, double initial_sigma_px);

  /// One ok VRO step: the frames' features, every descriptor match (previous ↔ current) and
  /// the fitted motion T_prev_cur. Tracks are formed with the last step's matches when its
  /// current frame is this step's previous one (the same keypoints); a step that broke the
  /// chain (a failure, a reset) just starts a new one. Nothing when disabled.
  void add(const FrameFeatures& previous, const FrameFeatures& current,
           std::span<const Match> matches, const core::Pose& T_prev_cur,
           const camera::PinholeCamera& camera);

  /// σ_d [px], at most max_sigma_px; the initial σ before min_residuals tracks.
  double sigma_px() const { return sigma_px_; }
  /// Tracks in the window.
  std::size_t tracks() const { return lag2_.size(); }

 private:
  KeypointDriftConfig config_;
  double sigma_px_;
  ResidualWindow lag1_;  ///< two residuals per track, so twice the window
  ResidualWindow lag2_;
  // The last step: frames k−2 (a) and k−1 (b), b's keypoint → its match in a, and T_ab.
  bool has_pair_ = false;
  std::vector<Keypoint> a_;
  std::vector<Keypoint> b_;
  std::vector<std::size_t> match_in_a_;  ///< kNone where a keypoint of b had no match
  core::Pose T_ab_;
};

}  // namespace ekfslam::frontend
