#pragma once
// The paper's per-frame view (SPEC §10, its Fig. 3): on the left the intensity image, scaled
// up, with every map feature predicted at this step drawn as '+' at ĥ_k|k−1 with its search
// ellipse (S_k|k−1 at the χ²₂ gate of the ICM search, filter/individual_compatibility.hpp):
// blue unmatched, red LII, pink HII, amber an ICM rejected as an outlier; on the right the
// camera trajectory in the X–Z plane with the map features as red '+', the frame number,
// the filter's figures, the pass ratio of the consistency test and a mark at every reset;
// for a loop-closing method (ekf-fr-lc) a green line between the two positions of every loop
// accepted so far, and "LOOP ACCEPTED" at the step that accepted one.
// For `vro` (no map) the VRO inliers are drawn instead of features.

#include <opencv2/core/mat.hpp>

#include <cstddef>
#include <vector>

#include "ekfslam/core/types.hpp"
#include "ekfslam/frontend/feature_extractor.hpp"
#include "ekfslam/io/frame.hpp"
#include "ekfslam/pipeline/estimator.hpp"

namespace ekfslam::viz {

struct OverlayConfig {
  /// Magnification of the intensity image; 0 = the smallest integer that makes it at least
  /// `min_image_height` pixels high (3 for a 176×144 SR4000 image, 1 for 640×480).
  int image_scale = 0;
  int min_image_height = 400;
  /// χ²₂ probability of the drawn ellipses: the run's ekf.icm.gate_probability (9.21 at 0.99).
  double gate_probability = 0.99;
  /// How a 16-bit intensity image becomes 8-bit grey (the run's features.intensity).
  frontend::IntensityMapping intensity;
};

/// Throws ConfigError naming the field when a value is out of range.
void validate(const OverlayConfig& config);

/// An accepted loop: indices into RunTrack::positions() of its two steps.
struct TrackLoop {
  std::size_t earlier = 0;
  std::size_t later = 0;
  bool operator==(const TrackLoop&) const = default;
};

/// The camera path of a run so far, the steps at which the filter was reset and the loops
/// accepted. Every processed step of the run is added, in order, so that a position's index
/// is its step's (StepResult::loops_accepted counts steps so).
class RunTrack {
 public:
  /// Appends the step's camera position; marks it when the step reset the filter, and
  /// records each loop it accepted (one whose earlier step was never added is left out).
  void add(const pipeline::StepResult& step);
  const std::vector<Vec3>& positions() const { return positions_; }
  /// Indices into positions() of the steps that reset the filter.
  const std::vector<std::size_t>& resets() const { return resets_; }
  const std::vector<TrackLoop>& loops() const { return loops_; }

 private:
  std::vector<Vec3> positions_;
  std::vector<std::size_t> resets_;
  std::vector<TrackLoop> loops_;
};

/// The view of one step: `step` is the result of `frame` (number `frame_index`), `track`
/// the run up to and including it. The per-feature data comes from an estimator that
/// records features (pipeline::Estimator::set_record_features); without it only the image,
/// the trajectory and the figures are drawn. The canvas is CV_8UC3 (BGR), its width and
/// height even (as H.264 needs), the same size for every frame of one camera. Throws
/// InputError when the frame has no intensity image of a supported type.
cv::Mat render_overlay(std::size_t frame_index, const pipeline::StepResult& step,
                       const io::Frame& frame, const RunTrack& track, const OverlayConfig& config);

}  // namespace ekfslam::viz
