// ekf-fr-lc's step records (loop/step_log.hpp): the same records, in order, from the temporary
// file as from memory, read back any number of times while the run goes on.

#include "ekfslam/loop/step_log.hpp"

#include <gtest/gtest.h>

#include <stdexcept>
#include <vector>

#include "ekfslam/core/random.hpp"
#include "support/random_pose.hpp"

namespace ekfslam::loop {
namespace {

std::vector<StepRecord> records(std::size_t n, std::uint64_t seed) {
  core::RandomSource rng(seed);
  std::vector<StepRecord> out;
  for (std::size_t i = 0; i < n; ++i) {
    StepRecord r;
    r.timestamp = 0.1 * static_cast<double>(i) + 1e-7;
    r.node = i == 0 ? StepRecord::no_node : static_cast<std::uint32_t>(i / 3);
    r.T_node_cam = test::random_pose(rng, 5.0, 3.0);
    r.T_world_cam = test::random_pose(rng, 50.0, 3.0);
    out.push_back(r);
  }
  return out;
}

std::vector<StepRecord> read_back(const StepLog& log) {
  std::vector<StepRecord> out;
  log.for_each([&](const StepRecord& r) { out.push_back(r); });
  return out;
}

void expect_equal(const std::vector<StepRecord>& a, const std::vector<StepRecord>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].timestamp, b[i].timestamp) << i;  // bit for bit
    EXPECT_EQ(a[i].node, b[i].node) << i;
    EXPECT_EQ(a[i].T_node_cam.t, b[i].T_node_cam.t) << i;
    EXPECT_EQ(a[i].T_node_cam.q, b[i].T_node_cam.q) << i;
    EXPECT_EQ(a[i].T_world_cam.t, b[i].T_world_cam.t) << i;
    EXPECT_EQ(a[i].T_world_cam.q, b[i].T_world_cam.q) << i;
  }
}

TEST(StepLog, GivesBackEveryRecordInOrderFromTheFileAndFromMemory) {
  for (const StepLog::Storage storage :
       {StepLog::Storage::temporary_file, StepLog::Storage::memory}) {
    StepLog log(storage);
    EXPECT_EQ(log.storage(), storage);                     // this machine can make temporary files
    const std::vector<StepRecord> all = records(2500, 3);  // more than one read block
    std::vector<StepRecord> written;
    EXPECT_TRUE(read_back(log).empty());
    for (std::size_t i = 0; i < all.size(); ++i) {
      log.push_back(all[i]);
      written.push_back(all[i]);
      if (i == 10 || i == 1500) {  // read mid-run, then go on appending
        expect_equal(read_back(log), written);
      }
    }
    EXPECT_EQ(log.size(), all.size());
    expect_equal(read_back(log), all);
    expect_equal(read_back(log), all);
  }
}

TEST(StepLog, AppendsAtTheEndAfterAVisitThatThrew) {
  StepLog log;
  const std::vector<StepRecord> all = records(20, 5);
  for (std::size_t i = 0; i < 10; ++i) {
    log.push_back(all[i]);
  }
  EXPECT_THROW(log.for_each([](const StepRecord&) { throw std::runtime_error("stop"); }),
               std::runtime_error);
  for (std::size_t i = 10; i < 20; ++i) {
    log.push_back(all[i]);
  }
  expect_equal(read_back(log), all);
}

}  // namespace
}  // namespace ekfslam::loop
