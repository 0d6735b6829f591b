#include "ekfslam/filter/reference_pose.hpp"

#include "ekfslam/filter/motion_model.hpp"

namespace ekfslam::filter {

PoseWithCovariance camera_in_reference(const EkfState& state) {
  const Mat7 P_ss = state.P.topLeftCorner<kPoseSize, kPoseSize>();
  if (!state.has_origin) {
    return {state.T_world_cam(), P_ss};
  }
  Mat7 F;
  Mat7 G;
  PoseWithCovariance result;
  result.T = propagate_pose(state.origin(), state.T_world_cam(), &F, &G);
  const Eigen::Index o = state.origin_offset();
  const Mat7 P_so = state.P.block<kPoseSize, kOriginSize>(0, o);
  const Mat7 P_oo = state.P.block<kOriginSize, kOriginSize>(o, o);
  const Mat7 cross = G * P_so * F.transpose();
  const Mat7 P = G * P_ss * G.transpose() + cross + cross.transpose() + F * P_oo * F.transpose();
  result.P = 0.5 * (P + P.transpose());
  return result;
}

}  // namespace ekfslam::filter
