#include <gtest/gtest.h>

#include "ekfslam/core/error.hpp"
#include "ekfslam/eval/association.hpp"
#include "eval_fixtures.hpp"

namespace ekfslam::eval {
namespace {

using test::at_stamps;

std::vector<std::pair<std::size_t, std::size_t>> as_pairs(const std::vector<IndexPair>& pairs) {
  std::vector<std::pair<std::size_t, std::size_t>> out;
  for (const IndexPair& p : pairs) {
    out.emplace_back(p.gt, p.est);
  }
  return out;
}

using Pairs = std::vector<std::pair<std::size_t, std::size_t>>;

TEST(Associate, IdenticalStampsPairInOrder) {
  const auto gt = at_stamps({0.0, 0.1, 0.2, 0.3});
  EXPECT_EQ(as_pairs(associate(gt, gt)), (Pairs{{0, 0}, {1, 1}, {2, 2}, {3, 3}}));
}

TEST(Associate, ToleratesJitterBelowMaxDt) {
  const auto gt = at_stamps({0.0, 0.1, 0.2, 0.3, 0.4});
  const auto est = at_stamps({0.005, 0.092, 0.212, 0.3195, 0.381});
  EXPECT_EQ(as_pairs(associate(gt, est)), (Pairs{{0, 0}, {1, 1}, {2, 2}, {3, 3}, {4, 4}}));
}

TEST(Associate, SkipsMissingStampsOnEitherSide) {
  const auto gt = at_stamps({0.0, 0.1, 0.2, 0.3, 0.4, 0.5});
  // No estimate near 0.1 and 0.4; one estimate (0.65) past the ground truth.
  const auto est = at_stamps({0.001, 0.199, 0.302, 0.501, 0.65});
  EXPECT_EQ(as_pairs(associate(gt, est)), (Pairs{{0, 0}, {2, 1}, {3, 2}, {5, 3}}));
}

TEST(Associate, GreedyOnSmallestTimeDifferenceFirst) {
  // Walking the ground truth in order would give 1.000–1.009 (0.009 s) and leave 1.010
  // unmatched; associate.py takes the closest candidate, 1.010–1.009 (0.001 s), first.
  const auto gt = at_stamps({1.000, 1.010});
  const auto est = at_stamps({1.009});
  EXPECT_EQ(as_pairs(associate(gt, est)), (Pairs{{1, 0}}));
}

TEST(Associate, UsesEachPoseAtMostOnce) {
  const auto gt = at_stamps({1.0});
  const auto est = at_stamps({0.995, 1.003});
  EXPECT_EQ(as_pairs(associate(gt, est)), (Pairs{{0, 1}}));
  EXPECT_EQ(as_pairs(associate(est, gt)), (Pairs{{1, 0}}));
}

TEST(Associate, MaxDtIsExclusive) {
  const auto gt = at_stamps({1.0, 2.0});
  const auto est = at_stamps({1.5, 2.25});  // exactly 0.5 s and 0.25 s away
  EXPECT_EQ(as_pairs(associate(gt, est, 0.5)), (Pairs{{1, 1}}));
}

TEST(Associate, UnsortedInputGivesPairsInTimeOrder) {
  const auto gt = at_stamps({0.3, 0.1, 0.2});
  const auto est = at_stamps({0.2, 0.31, 0.1});
  EXPECT_EQ(as_pairs(associate(gt, est)), (Pairs{{1, 2}, {2, 0}, {0, 1}}));
}

TEST(Associate, RejectsANonPositiveMaxDt) {
  const auto gt = at_stamps({0.0});
  EXPECT_THROW(associate(gt, gt, 0.0), ConfigError);
  EXPECT_THROW(associate(gt, gt, -1.0), ConfigError);
  EXPECT_THROW(associate(gt, gt, std::nan("")), ConfigError);
}

TEST(RequireOverlap, NamesBothTimeRanges) {
  const auto gt = at_stamps({0.0, 1.0, 2.0});
  const auto est = at_stamps({100.0, 101.0, 102.5});
  const auto pairs = associate(gt, est);
  EXPECT_TRUE(pairs.empty());
  try {
    require_overlap(gt, est, pairs);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("do not overlap"), std::string::npos) << what;
    EXPECT_NE(what.find("3 poses, 0.000000 .. 2.000000 s"), std::string::npos) << what;
    EXPECT_NE(what.find("3 poses, 100.000000 .. 102.500000 s"), std::string::npos) << what;
  }
  EXPECT_NO_THROW(require_overlap(gt, gt, associate(gt, gt)));
  EXPECT_THROW(require_overlap(gt, gt, associate(gt, gt), 4), InputError);
}

}  // namespace
}  // namespace ekfslam::eval
