// The progress meter and its line: rate, time left, width, and how often it reports, on an
// injected clock (no sleeps, no timing).

#include "ekfslam/core/progress.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <string>

namespace ekfslam::core {
namespace {

// A clock the test moves by hand.
struct FakeClock {
  double now_s = 100.0;
  SecondsClock clock() {
    return [this] { return now_s; };
  }
};

TEST(Progress, RateAndTimeLeftFollowTheCountAndTheClock) {
  FakeClock t;
  ProgressMeter meter(100, 0.1, t.clock());
  meter.update(0);
  EXPECT_EQ(meter.state().done, 0u);
  EXPECT_FALSE(meter.state().rate_per_s);
  t.now_s += 2.0;
  meter.update(20);
  const ProgressState s = meter.state();
  EXPECT_EQ(s.done, 20u);
  EXPECT_EQ(s.total, 100u);
  EXPECT_DOUBLE_EQ(s.elapsed_s, 2.0);
  ASSERT_TRUE(s.rate_per_s);
  EXPECT_DOUBLE_EQ(*s.rate_per_s, 10.0);
  ASSERT_TRUE(s.remaining_s);
  EXPECT_DOUBLE_EQ(*s.remaining_s, 8.0);  // 80 more at 10 a second
  t.now_s += 8.0;
  meter.update(100);
  EXPECT_DOUBLE_EQ(*meter.state().remaining_s, 0.0);
  EXPECT_DOUBLE_EQ(*meter.state().rate_per_s, 10.0);
}

TEST(Progress, TheRateCountsFromTheFirstUpdate) {
  FakeClock t;
  ProgressMeter meter(101, 0.1, t.clock());
  t.now_s += 5.0;  // setup before the first item
  meter.update(1);
  EXPECT_FALSE(meter.state().rate_per_s) << "one item in no time is no rate";
  EXPECT_FALSE(meter.state().remaining_s);
  t.now_s += 1.0;
  meter.update(11);
  ASSERT_TRUE(meter.state().rate_per_s);
  EXPECT_DOUBLE_EQ(*meter.state().rate_per_s, 10.0);
  EXPECT_DOUBLE_EQ(*meter.state().remaining_s, 9.0);
  EXPECT_DOUBLE_EQ(meter.state().elapsed_s, 6.0);
}

TEST(Progress, NothingDoneYetHasNoRateAndNoTimeLeft) {
  FakeClock t;
  ProgressMeter meter(5, 0.1, t.clock());
  t.now_s += 3.0;
  EXPECT_TRUE(meter.update(0));
  EXPECT_FALSE(meter.state().rate_per_s);
  EXPECT_FALSE(meter.state().remaining_s);
  const std::string line = format_progress(meter.state(), "run", "frame", 80);
  EXPECT_NE(line.find("0/5 frames"), std::string::npos) << line;
  EXPECT_NE(line.find("--:-- left"), std::string::npos) << line;
}

TEST(Progress, CountsNeverGoBackNorPastTheTotal) {
  FakeClock t;
  ProgressMeter meter(10, 0.1, t.clock());
  meter.update(6);
  meter.update(4);  // a late report from a slower worker
  EXPECT_EQ(meter.state().done, 6u);
  meter.update(12);
  EXPECT_EQ(meter.state().done, 10u);
}

TEST(Progress, ReportsAtABoundedRateNotPerItem) {
  FakeClock t;
  ProgressMeter meter(1000, 0.1, t.clock());
  std::size_t reports = 0;
  // 1000 frames at 1 ms each: one second of work, at most 10 reports a second.
  for (std::size_t done = 1; done <= 1000; ++done) {
    t.now_s += 0.001;
    reports += meter.update(done) ? 1 : 0;
  }
  EXPECT_GE(reports, 10u);
  EXPECT_LE(reports, 12u);  // the first, one per 0.1 s, and the last
}

TEST(Progress, TheFirstUpdateAndTheEndAreAlwaysReportedTheEndOnce) {
  FakeClock t;
  ProgressMeter meter(3, 0.1, t.clock());
  EXPECT_TRUE(meter.update(1));   // the first
  EXPECT_FALSE(meter.update(2));  // no time has passed
  EXPECT_TRUE(meter.update(3));   // the end, however soon
  EXPECT_FALSE(meter.update(3));  // and only once
  t.now_s += 0.5;
  EXPECT_TRUE(meter.update(3));  // time passed: due again
}

TEST(Progress, SlowItemsAreReportedEveryTime) {
  FakeClock t;
  ProgressMeter meter(4, 0.1, t.clock());
  for (std::size_t done = 1; done <= 4; ++done) {
    t.now_s += 5.0;
    EXPECT_TRUE(meter.update(done)) << done;
  }
}

TEST(Progress, DurationsReadAsClockTimes) {
  EXPECT_EQ(format_duration(0.0), "0:00");
  EXPECT_EQ(format_duration(7.4), "0:07");
  EXPECT_EQ(format_duration(59.6), "1:00");
  EXPECT_EQ(format_duration(754.0), "12:34");
  EXPECT_EQ(format_duration(3723.0), "1:02:03");
  EXPECT_EQ(format_duration(-1.0), "--:--");
  EXPECT_EQ(format_duration(std::numeric_limits<double>::infinity()), "--:--");
}

TEST(Progress, FastItemsPerSecondSlowOnesSecondsEach) {
  EXPECT_EQ(format_rate(45.24, "frame", false), "45.2 frames/s");
  EXPECT_EQ(format_rate(1.0, "run", false), "1.0 runs/s");
  EXPECT_EQ(format_rate(0.08, "run", true), "12.5 s/run");
  EXPECT_EQ(format_rate(0.0, "run", true), "");
}

TEST(Progress, SlowItemsShowTheirTimeAndTheStyleDoesNotFlipAtOneASecond) {
  FakeClock t;
  ProgressMeter meter(100, 0.1, t.clock());
  meter.update(0);
  t.now_s += 1.25;
  meter.update(1);  // 0.8 a second
  EXPECT_TRUE(meter.state().time_per_item);
  t.now_s += 0.75;
  meter.update(2);  // 1.0 a second: still seconds per run
  EXPECT_TRUE(meter.state().time_per_item);
  t.now_s += 0.5;
  meter.update(5);  // 2.0 a second
  EXPECT_FALSE(meter.state().time_per_item);
  t.now_s += 2.5;
  meter.update(6);  // 1.2 a second: still runs per second
  EXPECT_FALSE(meter.state().time_per_item);
  const std::string line = format_progress(meter.state(), "", "run", 80);
  EXPECT_NE(line.find("1.2 runs/s"), std::string::npos) << line;
  t.now_s += 10.0;
  meter.update(7);  // 0.47 a second
  EXPECT_TRUE(meter.state().time_per_item);
}

ProgressState example_state() {
  ProgressState s;
  s.done = 123;
  s.total = 549;
  s.elapsed_s = 2.72;
  s.rate_per_s = 45.2;
  s.remaining_s = 9.4;
  return s;
}

TEST(Progress, TheLineHoldsLabelBarPercentCountRateAndTimeLeft) {
  const std::string line = format_progress(example_state(), "ekf-fr", "frame", 100);
  EXPECT_EQ(line,
            "ekf-fr [######........................]  22%  123/549 frames  45.2 frames/s  0:09 "
            "left");
  EXPECT_LE(line.size(), 99u);
}

TEST(Progress, TheLineFitsTheTerminalLosingTheBarThenTheLabel) {
  const ProgressState s = example_state();
  const std::string tail = " 22%  123/549 frames  45.2 frames/s  0:09 left";
  // The bar leaves room for the widest figures of this total.
  const std::size_t widest =
      std::string(" 22%  123/549 frames  9999.9 frames/s  1:00:00 left").size();
  for (std::size_t width = 1; width <= 120; ++width) {
    const std::string line = format_progress(s, "ekf-fr", "frame", width);
    EXPECT_LE(line.size(), width - 1) << width;  // never the last column: no wrap
  }
  // The bar shrinks to 10 columns before it goes.
  const std::string narrow = format_progress(s, "ekf-fr", "frame", 7 + 13 + widest + 1);
  EXPECT_EQ(narrow, "ekf-fr [##........] " + tail);
  EXPECT_EQ(format_progress(s, "ekf-fr", "frame", 7 + 13 + widest), "ekf-fr " + tail);
  EXPECT_EQ(format_progress(s, "ekf-fr", "frame", 7 + tail.size() + 1), "ekf-fr " + tail);
  EXPECT_EQ(format_progress(s, "ekf-fr", "frame", tail.size() + 1), tail);
  EXPECT_EQ(format_progress(s, "ekf-fr", "frame", 11), tail.substr(0, 10));
}

TEST(Progress, TheBarKeepsItsWidthAsTheFiguresChange) {
  ProgressState s;
  s.total = 120;
  std::size_t bar_end = std::string::npos;
  for (const std::size_t done : {1, 15, 99, 120}) {
    s.done = done;
    s.rate_per_s = done == 1 ? 1e5 : 0.5 * static_cast<double>(done);  // 1.0 s/frame .. 60/s
    s.remaining_s = done == 1 ? 7200.0 : 3.0;
    const std::string line = format_progress(s, "paper-indoor-7", "frame", 80);
    const std::size_t end = line.find(']');
    if (bar_end == std::string::npos) {
      bar_end = end;
    }
    EXPECT_EQ(end, bar_end) << line;
    EXPECT_NE(line.find(std::to_string(done) + "/120 frames"), std::string::npos) << line;
  }
  s.done = 7;
  EXPECT_NE(format_progress(s, "", "frame", 80).find("  7/120 frames"), std::string::npos)
      << "the count as wide as the total";
}

TEST(Progress, AFinishedLineIsAFullBar) {
  ProgressState s;
  s.done = 8;
  s.total = 8;
  s.rate_per_s = 0.05;
  s.remaining_s = 0.0;
  s.time_per_item = true;
  EXPECT_EQ(format_progress(s, "benchmark", "run", 100),
            "benchmark [##############################] 100%  8/8 runs  20.0 s/run  0:00 left");
}

}  // namespace
}  // namespace ekfslam::core
