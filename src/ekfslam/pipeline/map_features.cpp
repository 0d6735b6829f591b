#include "ekfslam/pipeline/map_features.hpp"

namespace ekfslam::pipeline {

std::vector<MapFeature> map_features(const filter::EkfState& state) {
  std::vector<MapFeature> map;
  map.reserve(state.features.size());
  for (std::size_t i = 0; i < state.features.size(); ++i) {
    const Eigen::Index offset = filter::feature_offset(i);
    map.push_back(
        {state.features[i].id, state.p_world_feature(i), state.P.block<3, 3>(offset, offset)});
  }
  return map;
}

}  // namespace ekfslam::pipeline
