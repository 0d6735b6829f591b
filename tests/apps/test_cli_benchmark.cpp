// The command line's suites: `ekfslam benchmark` (real, stress) and `ekfslam consistency`,
// their exit codes, output and files.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "cli_runner.hpp"
#include "support/test_data.hpp"
#include "support/wall_dataset.hpp"

namespace ekfslam {
namespace {

using Result = test::CliResult;
using test::contains;
using test::run_cli;

TEST(Cli, BenchmarkWritesItsTablesAndPrintsTheWallTime) {
  test::ScratchDir dir("cli_benchmark");
  test::write_wall_dataset(dir.path() / "data" / "wall", 4);
  const auto out = dir.path() / "out";
  const Result r = run_cli("benchmark --suite real --data " + (dir.path() / "data").string() +
                           " --methods vro,cv-icp --runs 2 --jobs 2 --out " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(contains(r.output, "[3/3]")) << r.output;
  EXPECT_TRUE(contains(r.output, "| wall | vro | 2 |")) << r.output;
  EXPECT_TRUE(contains(r.output, "| wall | cv-icp | 1 |")) << r.output;
  EXPECT_TRUE(contains(r.output, "wall time")) << r.output;
  for (const char* file : {"table.md", "table.csv", "results.json"}) {
    EXPECT_TRUE(std::filesystem::exists(out / file)) << file;
  }
  EXPECT_TRUE(std::filesystem::exists(out / "runs" / "wall" / "vro-seed1" / "trajectory.txt"));
  // The sequence's HTML report: the first run of each method, not every seed.
  const auto report = out / "report" / "wall.html";
  EXPECT_TRUE(contains(r.output, "wrote " + report.string())) << r.output;
  std::ifstream in(report);
  const std::string html((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_TRUE(contains(html, "<svg")) << html.substr(0, 2000);
  EXPECT_TRUE(contains(html, "cv-icp")) << html.substr(0, 2000);
  // Two runs of one method would be labelled "vro · <folder>".
  EXPECT_TRUE(contains(html, "vro")) << html.substr(0, 2000);
  EXPECT_FALSE(contains(html, "vro · ")) << "one run per method";
}

TEST(Cli, StressSuiteRunsItsSimulatedSequencesAndChecksTheTargets) {
  test::ScratchDir dir("cli_stress");
  const auto out = dir.path() / "out";
  std::string data;
  if (const auto tum = test::shared_data("7scenes_1000")) {
    data = " --data " + tum->string();  // adds the three derived sequences
  }
  const Result r = run_cli("benchmark --suite stress --frames 3 --methods vro,ekf-fr --runs 1" +
                           data + " --jobs 2 --out " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* text : {"## Stress", "| stress-indoor7-fps1.5 |", "| stress-lowtexture |",
                           "| stress-fastturn |", "ekf-fr jumps", "Targets:", "wall time"}) {
    EXPECT_TRUE(contains(r.output, text)) << text << "\n" << r.output;
  }
  EXPECT_TRUE(contains(r.output, "- PASS ") || contains(r.output, "- FAIL ")) << r.output;
  EXPECT_TRUE(std::filesystem::exists(out / "data" / "stress-fastturn" / "groundtruth.txt"));
  if (data.empty()) {
    EXPECT_TRUE(contains(r.output, "note: no --data")) << r.output;
  } else {
    EXPECT_TRUE(contains(r.output, "| 7scenes_1000-degraded |")) << r.output;
    EXPECT_TRUE(std::filesystem::exists(out / "data" / "7scenes_1000-every20" / "rgb.txt"));
  }
  // --data must be a TUM folder to derive from.
  test::write_wall_dataset(dir.path() / "wall", 3);
  const Result tof =
      run_cli("benchmark --suite stress --frames 3 --methods vro --data " +
              (dir.path() / "wall").string() + " --out " + (dir.path() / "o2").string());
  EXPECT_EQ(tof.exit_code, 1) << tof.output;
  EXPECT_TRUE(contains(tof.output, "TUM folder")) << tof.output;
}

TEST(Cli, ConsistencyWritesItsFilesAndPrintsTheFigures) {
  test::ScratchDir dir("cli_consistency");
  const auto out = dir.path() / "out";
  const Result r = run_cli("consistency --runs 2 --steps 6 --jobs 2 --out " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* text : {"ekf-fr-paper", "ekf-fr-exact", "inside", "resets", "wall time"}) {
    EXPECT_TRUE(contains(r.output, text)) << text << "\n" << r.output;
  }
  for (const char* file : {"nees.csv", "summary.csv", "summary.json", "nees.svg"}) {
    EXPECT_TRUE(std::filesystem::exists(out / file)) << file;
  }
}

TEST(Cli, BenchmarkMistakesAreNamed) {
  test::ScratchDir dir("cli_benchmark_bad");
  test::write_wall_dataset(dir.path() / "data" / "wall", 3);
  const std::string data = " --data " + (dir.path() / "data").string();
  const std::string out = " --out " + (dir.path() / "out").string();
  const Result suite = run_cli("benchmark --suite paper-table9" + data + out);
  EXPECT_NE(suite.exit_code, 0);
  EXPECT_TRUE(contains(suite.output, "--suite")) << suite.output;
  EXPECT_TRUE(contains(suite.output, "real")) << suite.output;
  const Result method = run_cli("benchmark --suite real --methods vro,slam9000" + data + out);
  EXPECT_EQ(method.exit_code, 1) << method.output;
  EXPECT_TRUE(contains(method.output, "'slam9000'")) << method.output;
  EXPECT_TRUE(contains(method.output, "cv-rgbd")) << method.output;  // names the known ones
  const Result no_data = run_cli("benchmark --suite real" + out);
  EXPECT_EQ(no_data.exit_code, 1) << no_data.output;
  EXPECT_TRUE(contains(no_data.output, "--data")) << no_data.output;
  const Result empty =
      run_cli("benchmark --data " + (dir.path() / "data" / "wall" / "range").string() + out);
  EXPECT_EQ(empty.exit_code, 1) << empty.output;
  EXPECT_TRUE(contains(empty.output, "no dataset found")) << empty.output;
  const Result runs = run_cli("benchmark --runs 0" + data + out);
  EXPECT_NE(runs.exit_code, 0);
  EXPECT_TRUE(contains(runs.output, "--runs")) << runs.output;
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "out" / "table.md"));
}

}  // namespace
}  // namespace ekfslam
