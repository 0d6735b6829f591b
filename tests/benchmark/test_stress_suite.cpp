// Suite `stress`: its plan (sequences, methods) and its section of table.md on hand-made
// rows, without rendering or running anything.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "ekfslam/benchmark/stress_suite.hpp"
#include "ekfslam/benchmark/stress_table.hpp"
#include "ekfslam/benchmark/suite.hpp"
#include "ekfslam/methods/loop_methods.hpp"
#include "ekfslam/methods/methods.hpp"
#include "ekfslam/pipeline/run_sequence.hpp"
#include "ekfslam/sim/scenarios.hpp"

namespace ekfslam::benchmark {
namespace {

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

TEST(StressSuite, IsASuite) {
  const std::vector<std::string> names = suite_names();
  EXPECT_NE(std::find(names.begin(), names.end(), "stress"), names.end());
}

TEST(StressSuite, PlansTheSimulatedSequencesAndThoseDerivedFromData) {
  const std::vector<std::string> simulated = {"stress-indoor7-fps3",  "stress-indoor7-fps1.5",
                                              "stress-outdoor2-fps3", "stress-outdoor2-fps1.5",
                                              "stress-lowtexture",    "stress-notexture",
                                              "stress-fastturn",      "stress-indoor6-noise3"};
  EXPECT_EQ(stress_sequence_names(""), simulated);
  std::vector<std::string> all = simulated;
  for (const char* suffix : {"-every10", "-every20", "-degraded"}) {
    all.push_back(std::string("7scenes_1000") + suffix);
  }
  EXPECT_EQ(stress_sequence_names("/data/7scenes_1000/"), all);
  for (const std::string& name : all) {
    EXPECT_FALSE(stress_description(name).empty()) << name;
  }
  EXPECT_EQ(stress_description("paper-indoor-7"), "");
}

TEST(StressSuite, SimulatedSequencesNameKnownScenariosAndLowerTheFrameRate) {
  for (const SimulatedStress& s : stress_simulated_sequences()) {
    EXPECT_NO_THROW((void)sim::find_scenario(s.scenario)) << s.name;
    EXPECT_GT(s.fps, 0.0) << s.name;
    EXPECT_GT(s.sensor_noise_scale, 0.0) << s.name;
  }
  EXPECT_DOUBLE_EQ(stress_simulated_sequences().back().sensor_noise_scale, 3.0);
  const auto& derived = stress_derived_sequences();
  ASSERT_EQ(derived.size(), 3u);
  EXPECT_EQ(derived[0].options.step, 10u);
  EXPECT_EQ(derived[1].options.step, 20u);
  EXPECT_EQ(derived[2].options.step, 5u);
  EXPECT_DOUBLE_EQ(derived[2].options.contrast, 0.4);
  EXPECT_DOUBLE_EQ(derived[2].options.blur_sigma_px, 1.5);
  EXPECT_FALSE(derived[0].options.degrades_images());
}

TEST(StressSuite, RunsEveryMethodByDefault) {
  EXPECT_EQ(default_methods("stress"), methods::method_names());
  // vro, ekf, ekf-fr, the 4 baselines and, when built, ekf-fr-lc
  EXPECT_EQ(default_methods("stress").size(), 7u + methods::loop_method_names().size());
  EXPECT_EQ(default_methods("paper-table1"), (std::vector<std::string>{"vro", "ekf", "ekf-fr"}));
}

MethodRow row(std::size_t sequence, const std::string& method, double ate, double jumps) {
  MethodRow r;
  r.sequence = sequence;
  r.method = method;
  r.runs = 1;
  r.ate_rmse_m = statistic({ate});
  r.jumps = statistic({jumps});
  return r;
}

// Two sequences: on the first ekf-fr meets both targets, on the second it is 20 % worse
// than vro and jumps once; cv-rgbd averages 0.25 m against ekf-fr's 0.2 m.
SuiteReport hand_made_report() {
  SuiteReport report;
  report.suite = "stress";
  for (const char* name : {"stress-indoor7-fps3", "7scenes_1000-every20"}) {
    Sequence s;
    s.name = name;
    s.frames = 10;
    report.sequences.push_back(s);
  }
  report.rows = {
      row(0, "vro", 0.2, 0.0), row(0, "ekf-fr", 0.15, 0.0), row(0, "cv-rgbd", 0.3, std::nan("")),
      row(1, "vro", 0.2, 2.0), row(1, "ekf-fr", 0.25, 1.0), row(1, "cv-rgbd", 0.2, std::nan(""))};
  return report;
}

TEST(StressTable, ChecksTheTargetsPerSequenceAndOverTheSuite) {
  const std::string md = stress_markdown(hand_made_report());
  for (const char* needle :
       {"## Stress", "- `stress-indoor7-fps3` (10 frames): low frame rate",
        "| stress-indoor7-fps3 | 0.200 | – | 0.150 | 0.300 | – | – | – | 0.0 | – | 0.0 |",
        "- PASS stress-indoor7-fps3: ekf-fr ATE 0.150 m, vro's 0.200 m: ratio 0.75 (target ≤ 1.1)",
        "- PASS stress-indoor7-fps3: ekf-fr jumps 0.0 (target 0)",
        "- FAIL 7scenes_1000-every20: ekf-fr ATE 0.250 m, vro's 0.200 m: ratio 1.25 (target ≤ "
        "1.1)",
        "- FAIL 7scenes_1000-every20: ekf-fr jumps 1.0 (target 0)",
        "- PASS suite average over 2 sequences: ekf-fr ATE 0.200 m, cv-rgbd's 0.250 m (target: "
        "ekf-fr ≤ cv-rgbd)",
        "| **average** | **0.200** | **–** | **0.200** | **0.250** |",
        "ekf-fr ATE ≤ 1.1 × vro's on 1 of 2 sequences; no ekf-fr jump on 1 of 2."}) {
    EXPECT_TRUE(contains(md, needle)) << needle << "\n" << md;
  }
}

TEST(StressTable, MethodsThatDidNotRunAreNotChecked) {
  SuiteReport report = hand_made_report();
  report.rows.erase(std::remove_if(report.rows.begin(), report.rows.end(),
                                   [](const MethodRow& r) { return r.method == "cv-rgbd"; }),
                    report.rows.end());
  const std::string md = stress_markdown(report);
  EXPECT_FALSE(contains(md, "suite average")) << md;
  EXPECT_TRUE(contains(md, "on 1 of 2 sequences")) << md;
}

}  // namespace
}  // namespace ekfslam::benchmark
