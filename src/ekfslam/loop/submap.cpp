#include "ekfslam/loop/submap.hpp"

#include <Eigen/Cholesky>

#include "ekfslam/core/pose_error.hpp"

namespace ekfslam::loop {

Submap make_submap(std::size_t id, const pipeline::FilterProcess& process,
                   const std::vector<WorldKeyframe>& keyframes) {
  Submap submap;
  submap.id = id;
  submap.T_world_anchor = process.T_world_anchor;
  const core::Pose T_anchor_world = core::inverse(process.T_world_anchor);
  const Mat3 R_anchor_world = T_anchor_world.rotation();
  submap.p_anchor_features.reserve(process.features.size());
  submap.feature_covariances.reserve(process.features.size());
  for (const pipeline::MapFeature& f : process.features) {
    submap.p_anchor_features.push_back(T_anchor_world.transform(f.p_world_feature));
    submap.feature_covariances.push_back(R_anchor_world * f.covariance *
                                         R_anchor_world.transpose());
  }
  submap.descriptors = process.descriptors;
  submap.keyframes.reserve(keyframes.size());
  for (const WorldKeyframe& k : keyframes) {
    submap.keyframes.push_back({k.step, k.timestamp, core::compose(T_anchor_world, k.T_world_cam)});
  }
  return submap;
}

Mat6 relative_pose_covariance(const core::Pose& T_world_anchor, const core::Pose& T_world_cam,
                              const Mat7& P_pose) {
  Mat6 A = Mat6::Identity();
  A.topLeftCorner<3, 3>() = T_world_anchor.rotation().transpose();
  const Mat6 C = A * core::minimal_pose_covariance(T_world_cam.q, P_pose) * A.transpose();
  return 0.5 * (C + C.transpose());
}

SubmapLink make_link(const pipeline::FilterProcess& ended, const core::Pose& T_world_next_anchor,
                     double floor_sigma_t, double floor_sigma_r, const Mat6& fallback) {
  SubmapLink link;
  link.T_previous_next = core::compose(core::inverse(ended.T_world_anchor), T_world_next_anchor);
  Mat6 C = relative_pose_covariance(ended.T_world_anchor, ended.T_world_cam, ended.pose_covariance);
  C.diagonal().head<3>().array() += floor_sigma_t * floor_sigma_t;
  C.diagonal().tail<3>().array() += floor_sigma_r * floor_sigma_r;
  const bool usable = C.allFinite() && Eigen::LLT<Mat6>(C).info() == Eigen::Success;
  link.covariance = usable ? C : fallback;
  return link;
}

}  // namespace ekfslam::loop
