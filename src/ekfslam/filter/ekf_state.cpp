#include "ekfslam/filter/ekf_state.hpp"

namespace ekfslam::filter {

EkfState make_initial_state(const core::Pose& T_world_cam, const Mat7& P_pose,
                            std::uint64_t next_feature_id) {
  EkfState state;
  state.x = to_vector(T_world_cam);
  state.P = P_pose;
  state.next_feature_id = next_feature_id;
  return state;
}

EkfState make_robocentric_state(const Mat7& P_pose, std::uint64_t next_feature_id) {
  EkfState state;
  state.x.resize(kPoseSize + kOriginSize);
  state.x << to_vector(core::Pose{}), to_vector(core::Pose{});
  state.P = MatX::Zero(kPoseSize + kOriginSize, kPoseSize + kOriginSize);
  state.P.topLeftCorner<kPoseSize, kPoseSize>() = P_pose;
  state.next_feature_id = next_feature_id;
  state.has_origin = true;
  return state;
}

}  // namespace ekfslam::filter
