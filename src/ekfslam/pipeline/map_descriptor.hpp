#pragma once
// Which descriptor a map feature is matched by (issue "a map the filter can trust",
// candidate 4: a feature's track; docs/method.md, "the map's descriptors"). SPEC §2/§4.B
// stores each feature's descriptor once, at its initialization; as the view changes, a
// SIFT descriptor drifts away from it, the feature falls outside the descriptor-distance
// limit of the search (filter/individual_compatibility.hpp) and is dropped as obsolete
// although it is still in view. With `latest`, every feature the step's updates used (an
// LII or HII, verified by the in-filter RANSAC or its gate) takes the descriptor of the
// keypoint it was observed at, so the stored appearance follows the track.

#include <cstddef>
#include <vector>

#include "ekfslam/filter/individual_compatibility.hpp"
#include "ekfslam/frontend/features.hpp"

namespace ekfslam::pipeline {

enum class MapDescriptor {
  first,   ///< SPEC §4.B: the descriptor of the keypoint the feature was initialized from
  latest,  ///< [extension] the descriptor of its last inlier observation
};

/// `map` (row i: feature i) with the rows of the features among `inlier_features` replaced
/// by the descriptors of their ICMs' keypoints in `frame` (icm.matches: feature →
/// keypoint); the other rows as they are. Throws std::invalid_argument when the kinds or
/// dimensions differ or an index is out of range.
[[nodiscard]] frontend::Descriptors with_latest_descriptors(
    const frontend::Descriptors& map, const frontend::Descriptors& frame,
    const std::vector<filter::IndividuallyCompatibleMatch>& matches,
    const std::vector<std::size_t>& inlier_features);

}  // namespace ekfslam::pipeline
