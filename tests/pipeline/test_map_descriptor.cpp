// The map's descriptors following a feature's track (pipeline/map_descriptor.hpp).
#include "ekfslam/pipeline/map_descriptor.hpp"

#include <gtest/gtest.h>

#include <array>
#include <stdexcept>
#include <vector>

namespace ekfslam::pipeline {
namespace {

/// Rows of dimension 2, row i = (value_i, 0).
frontend::Descriptors rows(const std::vector<float>& values) {
  frontend::Descriptors d(frontend::DescriptorKind::float_l2, 2);
  for (const float v : values) {
    const std::array<float, 2> row = {v, 0.0f};
    d.push_back_floats(row.data());
  }
  return d;
}

filter::IndividuallyCompatibleMatch match(std::size_t feature, std::size_t keypoint) {
  filter::IndividuallyCompatibleMatch m;
  m.feature = feature;
  m.keypoint = keypoint;
  return m;
}

TEST(MapDescriptor, InliersTakeTheirKeypointsDescriptorsTheOthersKeepTheirs) {
  const frontend::Descriptors map = rows({1, 2, 3, 4});
  const frontend::Descriptors frame = rows({10, 20, 30});
  // Features 0, 2 and 3 matched (to keypoints 2, 0, 1); 0 and 3 are inliers, 2 an outlier.
  const frontend::Descriptors out =
      with_latest_descriptors(map, frame, {match(0, 2), match(2, 0), match(3, 1)}, {3, 0});
  ASSERT_EQ(out.size(), 4u);
  EXPECT_EQ(out.float_row(0)[0], 30.0f);
  EXPECT_EQ(out.float_row(1)[0], 2.0f);  // not matched
  EXPECT_EQ(out.float_row(2)[0], 3.0f);  // matched, not an inlier
  EXPECT_EQ(out.float_row(3)[0], 20.0f);
}

TEST(MapDescriptor, NoInlierLeavesTheMap) {
  const frontend::Descriptors map = rows({1, 2});
  const frontend::Descriptors out = with_latest_descriptors(map, rows({5}), {match(1, 0)}, {});
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out.float_row(0)[0], 1.0f);
  EXPECT_EQ(out.float_row(1)[0], 2.0f);
}

TEST(MapDescriptor, RejectsMismatchedInputs) {
  const frontend::Descriptors map = rows({1, 2});
  const frontend::Descriptors other_kind(frontend::DescriptorKind::binary_hamming, 2);
  EXPECT_THROW(static_cast<void>(with_latest_descriptors(map, other_kind, {}, {})),
               std::invalid_argument);
  EXPECT_THROW(static_cast<void>(with_latest_descriptors(map, rows({5}), {}, {2})),
               std::invalid_argument);
  EXPECT_THROW(static_cast<void>(with_latest_descriptors(map, rows({5}), {match(0, 1)}, {0})),
               std::invalid_argument);
}

}  // namespace
}  // namespace ekfslam::pipeline
