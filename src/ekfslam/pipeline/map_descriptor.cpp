#include "ekfslam/pipeline/map_descriptor.hpp"

#include <optional>
#include <stdexcept>

namespace ekfslam::pipeline {

frontend::Descriptors with_latest_descriptors(
    const frontend::Descriptors& map, const frontend::Descriptors& frame,
    const std::vector<filter::IndividuallyCompatibleMatch>& matches,
    const std::vector<std::size_t>& inlier_features) {
  if (map.kind() != frame.kind() || map.dimension() != frame.dimension()) {
    throw std::invalid_argument("with_latest_descriptors: map and frame descriptors differ");
  }
  std::vector<bool> inlier(map.size(), false);
  for (const std::size_t f : inlier_features) {
    if (f >= map.size()) {
      throw std::invalid_argument("with_latest_descriptors: inlier feature out of range");
    }
    inlier[f] = true;
  }
  std::vector<std::optional<std::size_t>> latest(map.size());
  for (const filter::IndividuallyCompatibleMatch& m : matches) {
    if (m.feature >= map.size() || m.keypoint >= frame.size()) {
      throw std::invalid_argument("with_latest_descriptors: match out of range");
    }
    if (inlier[m.feature]) {
      latest[m.feature] = m.keypoint;
    }
  }
  frontend::Descriptors out(map.kind(), map.dimension());
  out.reserve(map.size());
  for (std::size_t i = 0; i < map.size(); ++i) {
    if (latest[i]) {
      out.push_back(frame, *latest[i]);
    } else {
      out.push_back(map, i);
    }
  }
  return out;
}

}  // namespace ekfslam::pipeline
