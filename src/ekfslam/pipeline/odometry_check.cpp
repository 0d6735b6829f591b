#include "ekfslam/pipeline/odometry_check.hpp"

#include <Eigen/Cholesky>
#include <limits>

#include "ekfslam/core/pose_error.hpp"
#include "ekfslam/filter/motion_model.hpp"
#include "ekfslam/pipeline/world_pose_covariance.hpp"

namespace ekfslam::pipeline {

void OdometryChain::restart(const core::Pose& T_world_cam, const Mat7& P_pose) {
  T_world_cam_ = T_world_cam;
  P_ = P_pose;
}

void OdometryChain::advance(const core::Pose& T_prev_cur, const Mat7& Q) {
  P_ = propagate_pose_covariance(T_world_cam_, P_, T_prev_cur, Q);
  T_world_cam_ = filter::propagate_pose(T_world_cam_, T_prev_cur);
  T_world_cam_.q.normalize();
}

double OdometryChain::squared_distance(const core::Pose& T_world_cam, const Mat7& P_pose) const {
  const Vec6 e = core::minimal_pose_error(T_world_cam, T_world_cam_);
  const Mat6 S = core::minimal_pose_covariance(T_world_cam.q, P_pose) +
                 core::minimal_pose_covariance(T_world_cam.q, P_);
  const Eigen::LLT<Mat6> llt(S);
  if (llt.info() != Eigen::Success || !e.allFinite()) {
    return std::numeric_limits<double>::infinity();
  }
  return e.dot(llt.solve(e));
}

}  // namespace ekfslam::pipeline
