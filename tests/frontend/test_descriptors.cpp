#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <vector>

#include "ekfslam/frontend/features.hpp"

namespace ekfslam::frontend {
namespace {

Descriptors float_set(const std::vector<std::array<float, 3>>& rows) {
  Descriptors d(DescriptorKind::float_l2, 3);
  for (const auto& row : rows) {
    d.push_back_floats(row.data());
  }
  return d;
}

Descriptors byte_set(const std::vector<std::array<std::uint8_t, 2>>& rows) {
  Descriptors d(DescriptorKind::binary_hamming, 2);
  for (const auto& row : rows) {
    d.push_back_bytes(row.data());
  }
  return d;
}

TEST(Descriptors, DefaultIsEmpty) {
  const Descriptors d;
  EXPECT_EQ(d.size(), 0u);
  EXPECT_TRUE(d.empty());
  EXPECT_EQ(d.kind(), DescriptorKind::float_l2);
  EXPECT_EQ(d.dimension(), 0u);
}

TEST(Descriptors, PushBackFloatsKeepsRows) {
  const Descriptors d = float_set({{0, 0, 0}, {3, 4, 0}, {1, 2, 2}});
  ASSERT_EQ(d.size(), 3u);
  EXPECT_FALSE(d.empty());
  EXPECT_EQ(d.float_row(1)[0], 3.0f);
  EXPECT_EQ(d.float_row(1)[1], 4.0f);
  EXPECT_EQ(d.float_row(2)[2], 2.0f);
}

TEST(Descriptors, L2DistanceMatchesHandComputedValues) {
  const Descriptors a = float_set({{0, 0, 0}, {3, 4, 0}});
  const Descriptors b = float_set({{1, 2, 2}, {3, 4, 12}});
  EXPECT_DOUBLE_EQ(a.distance(0, a, 1), 5.0);
  EXPECT_DOUBLE_EQ(a.distance(0, b, 0), 3.0);
  EXPECT_DOUBLE_EQ(a.distance(1, b, 0), std::sqrt(4.0 + 4.0 + 4.0));
  EXPECT_DOUBLE_EQ(a.distance(1, b, 1), 12.0);
  EXPECT_DOUBLE_EQ(b.distance(1, a, 1), 12.0);
  EXPECT_DOUBLE_EQ(a.distance(1, a, 1), 0.0);
}

TEST(Descriptors, HammingDistanceCountsDifferingBits) {
  const Descriptors d = byte_set({{0x00, 0x00}, {0xFF, 0x01}, {0x0F, 0xF0}});
  EXPECT_DOUBLE_EQ(d.distance(0, d, 1), 9.0);  // 8 + 1
  EXPECT_DOUBLE_EQ(d.distance(0, d, 2), 8.0);  // 4 + 4
  EXPECT_DOUBLE_EQ(d.distance(1, d, 2), 9.0);  // 0xF0 → 4, 0xF1 → 5
  EXPECT_DOUBLE_EQ(d.distance(2, d, 2), 0.0);
}

TEST(Descriptors, PushBackFromOtherSetCopiesTheRow) {
  const Descriptors src = byte_set({{0x12, 0x34}, {0xAB, 0xCD}});
  Descriptors dst(DescriptorKind::binary_hamming, 2);
  dst.push_back(src, 1);
  dst.push_back(src, 0);
  ASSERT_EQ(dst.size(), 2u);
  EXPECT_EQ(dst.byte_row(0)[0], 0xAB);
  EXPECT_EQ(dst.byte_row(0)[1], 0xCD);
  EXPECT_EQ(dst.byte_row(1)[0], 0x12);
  EXPECT_DOUBLE_EQ(dst.distance(0, src, 1), 0.0);
}

TEST(Descriptors, FilterKeepsFlaggedRowsInOrder) {
  Descriptors d = float_set({{1, 1, 1}, {2, 2, 2}, {3, 3, 3}, {4, 4, 4}});
  d.filter({false, true, false, true});
  ASSERT_EQ(d.size(), 2u);
  EXPECT_EQ(d.float_row(0)[0], 2.0f);
  EXPECT_EQ(d.float_row(1)[2], 4.0f);

  Descriptors b = byte_set({{1, 2}, {3, 4}, {5, 6}});
  b.filter({true, false, true});
  ASSERT_EQ(b.size(), 2u);
  EXPECT_EQ(b.byte_row(1)[1], 6);

  b.filter({false, false});
  EXPECT_TRUE(b.empty());
  EXPECT_EQ(b.kind(), DescriptorKind::binary_hamming);
  EXPECT_EQ(b.dimension(), 2u);
}

TEST(Descriptors, ReserveAndClearKeepTheLayout) {
  Descriptors d = float_set({{1, 2, 3}});
  d.reserve(100);
  EXPECT_EQ(d.size(), 1u);
  d.clear();
  EXPECT_TRUE(d.empty());
  EXPECT_EQ(d.dimension(), 3u);
  const std::array<float, 3> row{7, 8, 9};
  d.push_back_floats(row.data());
  EXPECT_EQ(d.size(), 1u);
  EXPECT_EQ(d.float_row(0)[2], 9.0f);
}

TEST(Descriptors, MisuseIsAProgrammingError) {
  Descriptors floats = float_set({{1, 2, 3}});
  Descriptors bytes = byte_set({{1, 2}});
  const Descriptors other_dim(DescriptorKind::float_l2, 4);
  const std::array<std::uint8_t, 2> byte_row{1, 2};
  const std::array<float, 3> float_row{1, 2, 3};

  EXPECT_THROW(floats.push_back(bytes, 0), std::invalid_argument);
  EXPECT_THROW(floats.push_back(floats, 1), std::out_of_range);
  EXPECT_THROW(floats.push_back_bytes(byte_row.data()), std::invalid_argument);
  EXPECT_THROW(bytes.push_back_floats(float_row.data()), std::invalid_argument);
  EXPECT_THROW(floats.filter({true, false}), std::invalid_argument);
  EXPECT_THROW(static_cast<void>(floats.distance(0, bytes, 0)), std::invalid_argument);
  EXPECT_THROW(static_cast<void>(floats.distance(0, other_dim, 0)), std::invalid_argument);
  EXPECT_THROW(static_cast<void>(floats.distance(1, floats, 0)), std::out_of_range);
}

}  // namespace
}  // namespace ekfslam::frontend
