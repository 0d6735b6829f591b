// Suite paper-table1 end to end on a short stretch of one simulated loop, and its table.

#include <gtest/gtest.h>

#include <fstream>
#include <iterator>
#include <string>

#include "ekfslam/benchmark/paper_table1.hpp"
#include "ekfslam/benchmark/suite.hpp"
#include "ekfslam/core/error.hpp"
#include "support/test_data.hpp"

namespace ekfslam::benchmark {
namespace {

std::string read_text(const std::filesystem::path& file) {
  std::ifstream in(file);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

SuiteOptions short_paper_suite(const std::filesystem::path& out) {
  SuiteOptions options;
  options.runs = 1;
  options.out_dir = out;
  options.simulation.scenarios = {"paper-indoor-7"};
  options.simulation.max_frames = 25;
  return options;
}

TEST(PaperTable1, RunsTheThreeMethodsOnASimulatedLoopAndWritesTableOne) {
  test::ScratchDir dir("paper_table1");
  const SuiteReport report = run_suite("paper-table1", short_paper_suite(dir.path() / "out"));
  ASSERT_EQ(report.sequences.size(), 1u);
  EXPECT_EQ(report.sequences[0].name, "paper-indoor-7");
  EXPECT_EQ(report.sequences[0].frames, 25u);
  EXPECT_FALSE(report.sequences[0].is_loop);  // 25 frames do not close the loop
  ASSERT_EQ(report.results.size(), 3u);
  EXPECT_EQ(report.failed_jobs(), 0u);
  for (const JobResult& r : report.results) {
    ASSERT_TRUE(r.metrics) << r.job.method;
    EXPECT_LT(r.metrics->ate_rmse_m, 0.1) << r.job.method;  // 2.4 s of a 0.3 m/s drive
  }
  const std::string md = read_text(dir.path() / "out" / "table.md");
  for (const char* needle : {"## Table I", "| 7 | paper-indoor-7 |", "**average**",
                             "paper (Table I)", "7.10", "Targets:"}) {
    EXPECT_NE(md.find(needle), std::string::npos) << needle << "\n" << md;
  }
  EXPECT_TRUE(
      std::filesystem::exists(dir.path() / "out" / "data" / "paper-indoor-7" / "groundtruth.txt"));
  EXPECT_TRUE(std::filesystem::exists(dir.path() / "out" / "results.json"));
}

TEST(PaperTable1, UnknownScenarioIsNamed) {
  test::ScratchDir dir("paper_table1_bad");
  SuiteOptions options = short_paper_suite(dir.path() / "out");
  options.simulation.scenarios = {"paper-indoor-9"};
  try {
    run_suite("paper-table1", options);
    ADD_FAILURE() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("paper-indoor-9"), std::string::npos) << e.what();
  }
}

TEST(PaperTable1, DefaultsToTheThreeMethodsOfThePaper) {
  EXPECT_EQ(paper_table1_methods(), (std::vector<std::string>{"vro", "ekf", "ekf-fr"}));
}

}  // namespace
}  // namespace ekfslam::benchmark
