#include "ekfslam/pipeline/map_features.hpp"

namespace ekfslam::pipeline {

std::vector<MapFeature> map_features(const filter::EkfState& state,
                                     const core::Pose& T_world_frame) {
  const Mat3 R = T_world_frame.rotation();
  std::vector<MapFeature> map;
  map.reserve(state.features.size());
  for (std::size_t i = 0; i < state.features.size(); ++i) {
    const Eigen::Index offset = filter::feature_offset(i);
    map.push_back({state.features[i].id, T_world_frame.transform(state.p_world_feature(i)),
                   R * state.P.block<3, 3>(offset, offset) * R.transpose()});
  }
  return map;
}

}  // namespace ekfslam::pipeline
