#pragma once
// A submap (docs/loop_closure.md): an ekf-fr filter process kept after its reset — its
// anchor pose, its features in the anchor's frame (points, 3×3 covariances, descriptors)
// and the keyframes it estimated — and the link to the next one: the relative pose of the
// next anchor (the reset's x̂_{k−1|k−1}, SPEC §5) with the covariance the process gives it.

#include <cstddef>
#include <vector>

#include "ekfslam/core/pose.hpp"
#include "ekfslam/core/types.hpp"
#include "ekfslam/frontend/features.hpp"
#include "ekfslam/pipeline/filter_process.hpp"

namespace ekfslam::loop {

struct Keyframe {
  std::size_t step = 0;  ///< index of the step in the run
  double timestamp = 0.0;
  core::Pose T_anchor_cam;  ///< the process's estimate, in its anchor's frame
};

struct Submap {
  std::size_t id = 0;
  core::Pose T_world_anchor;  ///< online (as ekf-fr estimated it, before any optimization)
  std::vector<Vec3> p_anchor_features;
  std::vector<Mat3> feature_covariances;  ///< in the anchor's axes [m²]
  frontend::Descriptors descriptors;      ///< row i describes p_anchor_features[i]
  std::vector<Keyframe> keyframes;
};

/// The relative pose between two consecutive anchors with its covariance over the minimal
/// coordinates of the pose graph (relative_pose_error.hpp).
struct SubmapLink {
  core::Pose T_previous_next;
  Mat6 covariance = Mat6::Identity();
};

/// The submap of a finished (or the running) filter process, with the keyframes it
/// estimated (their poses in the world, as reported, turned into the anchor's frame).
struct WorldKeyframe {
  std::size_t step = 0;
  double timestamp = 0.0;
  core::Pose T_world_cam;
};
Submap make_submap(std::size_t id, const pipeline::FilterProcess& process,
                   const std::vector<WorldKeyframe>& keyframes);

/// The covariance of T_anchor_cam = T_world_anchor⁻¹ ∘ T_world_cam over [δt (anchor
/// frame); δθ] from the process's 7×7 pose block over [r, q] (the anchor taken as exact):
/// diag(R_anchorᵀ, I) · core::minimal_pose_covariance(q_cam, P) · diag(R_anchor, I).
Mat6 relative_pose_covariance(const core::Pose& T_world_anchor, const core::Pose& T_world_cam,
                              const Mat7& P_pose);

/// The link from the process that ended to the next anchor `T_world_next_anchor`; its
/// covariance is that of the process's last pose (one step past the next anchor when a
/// consistency reset reruns step k: slightly conservative), floored at `floor_sigma_t` /
/// `floor_sigma_r` and replaced by `fallback` when not finite and positive definite (a
/// restart after a broken covariance, SPEC §8).
SubmapLink make_link(const pipeline::FilterProcess& ended, const core::Pose& T_world_next_anchor,
                     double floor_sigma_t = 1e-3, double floor_sigma_r = 1e-4,
                     const Mat6& fallback = Mat6::Identity());

}  // namespace ekfslam::loop
