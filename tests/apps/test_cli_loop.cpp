// ekf-fr-lc from the command line: its `loop:` keys reach the estimator, and `ekfslam report`
// shows its accepted loops. The sequence goes along the wall and back over the same path,
// so that its last keyframes see what its first ones saw: a loop the defaults accept.

#include <gtest/gtest.h>

#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "cli_runner.hpp"
#include "support/test_data.hpp"
#include "support/wall_dataset.hpp"

namespace ekfslam {
namespace {

using test::contains;

// Slides 0.02 m a frame to the right in front of the wall, then back.
io::Trajectory out_and_back(int frames_each_way) {
  io::Trajectory trajectory;
  for (int k = 0; k < 2 * frames_each_way; ++k) {
    const int along = k < frames_each_way ? k : 2 * frames_each_way - 1 - k;
    core::Pose T;
    T.t = Vec3(0.02 * along, 0.0, 0.0);
    trajectory.push_back({0.1 * k, T});
  }
  return trajectory;
}

nlohmann::json read_json(const std::filesystem::path& file) {
  std::ifstream in(file);
  return nlohmann::json::parse(in);
}

class CliLoop : public ::testing::Test {
 protected:
  void SetUp() override {
    EKFSLAM_REQUIRE_LOOP_CLOSURE();
    test::write_wall_dataset(data_, out_and_back(40));
  }
  test::CliResult run_lc(const std::string& name, const std::string& yaml = "") {
    std::string args = "run " + data_.string() + " --method ekf-fr-lc --quiet --out " +
                       (dir_.path() / name).string();
    if (!yaml.empty()) {
      const auto file = dir_.path() / (name + ".yaml");
      std::ofstream(file) << yaml;
      args += " --config " + file.string();
    }
    return test::run_cli(args);
  }
  test::ScratchDir dir_{"cli_loop"};
  std::filesystem::path data_ = dir_.path() / "wall";
};

TEST_F(CliLoop, ALoopKeyReachesTheEstimator) {
  const test::CliResult defaults = run_lc("defaults");
  ASSERT_EQ(defaults.exit_code, 0) << defaults.output;
  const nlohmann::json summary = read_json(dir_.path() / "defaults" / "summary.json");
  EXPECT_GT(summary["loop"]["accepted_loops"].get<std::size_t>(), 0u) << summary.dump(2);
  EXPECT_EQ(summary["config"]["loop"]["min_matches"].get<std::size_t>(), 10u);
  // log.jsonl: the steps that accepted loops name their earlier frames, as loops.jsonl does.
  std::vector<std::pair<std::size_t, std::size_t>> logged, listed;
  std::ifstream log(dir_.path() / "defaults" / "log.jsonl");
  for (std::string line; std::getline(log, line);) {
    const nlohmann::json step = nlohmann::json::parse(line);
    for (const auto& earlier : step.value("loops_accepted", nlohmann::json::array())) {
      logged.push_back({earlier.get<std::size_t>(), step["index"].get<std::size_t>()});
    }
  }
  std::ifstream loops(dir_.path() / "defaults" / "loops.jsonl");
  for (std::string line; std::getline(loops, line);) {
    const nlohmann::json c = nlohmann::json::parse(line);
    if (c["accepted"].get<bool>()) {
      listed.push_back({c["earlier_step"].get<std::size_t>(), c["later_step"].get<std::size_t>()});
    }
  }
  EXPECT_FALSE(logged.empty());
  EXPECT_EQ(logged, listed);

  // Keyframes and candidates need min_matches keypoints and matches: none has a million.
  const test::CliResult strict = run_lc("strict", "loop:\n  min_matches: 1000000\n");
  ASSERT_EQ(strict.exit_code, 0) << strict.output;
  const nlohmann::json s = read_json(dir_.path() / "strict" / "summary.json");
  EXPECT_EQ(s["loop"]["accepted_loops"].get<std::size_t>(), 0u) << s.dump(2);
  EXPECT_EQ(s["config"]["loop"]["min_matches"].get<std::size_t>(), 1000000u);

  const test::CliResult bad = run_lc("bad", "loop:\n  graph:\n    loop_loss: tukey\n");
  EXPECT_EQ(bad.exit_code, 1) << bad.output;
  EXPECT_TRUE(contains(bad.output, "'loop.graph.loop_loss' must be one of: none, huber, cauchy"))
      << bad.output;

  // The report of the run shows its loops: the section, the table, the lines on the plots.
  const auto html_file = dir_.path() / "report.html";
  const test::CliResult report = test::run_cli("report " + (dir_.path() / "defaults").string() +
                                               " --out " + html_file.string());
  ASSERT_EQ(report.exit_code, 0) << report.output;
  std::ifstream in(html_file);
  const std::string html((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_TRUE(contains(html, "<section id=\"loops\">")) << html;
  EXPECT_TRUE(contains(html, "<th>earlier frame</th>")) << html;
  EXPECT_TRUE(contains(html, ">loops · ekf-fr-lc</text>")) << html;
}

}  // namespace
}  // namespace ekfslam
