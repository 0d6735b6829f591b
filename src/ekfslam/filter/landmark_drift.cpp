#include "ekfslam/filter/landmark_drift.hpp"

namespace ekfslam::filter {

void add_landmark_drift(EkfState& state, const core::Pose& T_world_cam, double sigma_px, double fx,
                        double fy) {
  if (sigma_px <= 0.0) {
    return;
  }
  const Mat3 R = T_world_cam.rotation();
  const core::Pose T_cam_world = core::inverse(T_world_cam);
  for (std::size_t i = 0; i < state.feature_count(); ++i) {
    const double z = T_cam_world.transform(state.p_world_feature(i)).z();
    if (z <= 1e-9) {
      continue;
    }
    const double sx = sigma_px * z / fx;
    const double sy = sigma_px * z / fy;
    const Mat3 C =
        sx * sx * R.col(0) * R.col(0).transpose() + sy * sy * R.col(1) * R.col(1).transpose();
    const Eigen::Index c = feature_offset(i);
    state.P.block<kFeatureSize, kFeatureSize>(c, c) +=
        0.5 * (C + C.transpose());  // exactly symmetric
  }
}

}  // namespace ekfslam::filter
