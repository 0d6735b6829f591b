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

}  // namespace ekfslam::filter
