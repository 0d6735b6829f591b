#include "ekfslam/report/html_report.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <string>

#include "ekfslam/core/error.hpp"
#include "ekfslam/eval/trajectory_metrics.hpp"
#include "ekfslam/report/markup.hpp"
#include "ekfslam/report/run_record.hpp"
#include "report_fixtures.hpp"
#include "text_search.hpp"

namespace ekfslam::report {
namespace {

using test::contains;
using test::count_occurrences;
using test::read_text_file;

constexpr int kFrames = 30;

class ReportOnWall : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { runs_ = new test::WallRuns(kFrames); }
  static void TearDownTestSuite() { delete runs_; }
  static test::WallRuns* runs_;
};
test::WallRuns* ReportOnWall::runs_ = nullptr;

TEST_F(ReportOnWall, RunFoldersNameTheirDatasetAndGroundTruth) {
  const RunRecord run = read_run(runs_->run_dirs()[2]);
  EXPECT_EQ(run.method, "ekf-fr");
  EXPECT_EQ(run.name, "ekf-fr");
  EXPECT_EQ(run.summary.at("dataset").get<std::string>(), runs_->dataset().string());
  EXPECT_EQ(run.ground_truth_file, runs_->dataset() / "groundtruth.txt");
  ASSERT_TRUE(run.ground_truth.has_value());
  EXPECT_EQ(run.ground_truth->size(), static_cast<std::size_t>(kFrames));
  EXPECT_EQ(run.steps.size(), static_cast<std::size_t>(kFrames));
  EXPECT_EQ(run.trajectory.size(), static_cast<std::size_t>(kFrames));
  EXPECT_TRUE(run.has_filter());
  EXPECT_FALSE(read_run(runs_->run_dirs()[0]).has_filter());
}

TEST_F(ReportOnWall, HasEverySectionAndAPlotOfEach) {
  const std::string html = build_report(runs_->run_dirs());
  for (const char* id :
       {"summary", "trajectories", "error", "nees", "consistency", "nis", "loops", "timing"}) {
    EXPECT_TRUE(contains(html, std::string("<section id=\"") + id + "\">")) << id;
  }
  // trajectories 2, error 1, NEES 1, consistency timeline 2 and NIS 1 (ekf-fr only), timing 2
  EXPECT_EQ(count_occurrences(html, "<svg xmlns="), 9u);
  EXPECT_EQ(count_occurrences(html, "<svg class=\"plot-area\""), 9u);
  EXPECT_FALSE(contains(html, "no data"));
  for (const char* label :
       {">vro</text>", ">ekf</text>", ">ekf-fr</text>", ">ground truth</text>", "χ²(2) density",
        "Pass ratio of the consistency test · ekf-fr", "Stable features · ekf-fr",
        "Pose NEES against the ground truth (6 dof)"}) {
    EXPECT_TRUE(contains(html, label)) << label;
  }
}

TEST_F(ReportOnWall, SummaryTableShowsEachRunsAte) {
  const std::string html = build_report(runs_->run_dirs());
  const auto gt = io::read_tum_trajectory(runs_->dataset() / "groundtruth.txt");
  for (const auto& dir : runs_->run_dirs()) {
    const auto est = io::read_tum_trajectory(dir / "trajectory.txt");
    const eval::TrajectoryMetrics m = eval::evaluate_trajectory(gt, est);
    EXPECT_TRUE(contains(html, "<td>" + format_fixed(m.ate_rmse_m, 4) + "</td>")) << dir;
  }
}

TEST_F(ReportOnWall, NeedsNothingFromTheNetwork) {
  const std::string html = build_report(runs_->run_dirs());
  EXPECT_TRUE(contains(html, "Content-Security-Policy"));
  std::string without_namespace =
      std::regex_replace(html, std::regex("xmlns=\"http://www.w3.org/2000/svg\""), "");
  EXPECT_FALSE(contains(without_namespace, "http:")) << "a link or resource outside the file";
  EXPECT_FALSE(contains(without_namespace, "https:"));
  EXPECT_FALSE(contains(html, " src="));
}

TEST_F(ReportOnWall, AGroundTruthGivenReplacesTheNamedOne) {
  // Positions stretched by half: the estimate fits it worse, and the report shows that.
  const auto gt = io::read_tum_trajectory(runs_->dataset() / "groundtruth.txt");
  io::Trajectory stretched = gt;
  for (auto& pose : stretched) {
    pose.T_world_cam.t *= 1.5;
  }
  const auto file = runs_->scratch() / "stretched_gt.txt";
  io::write_tum_trajectory(file, stretched);
  const auto& dir = runs_->run_dirs()[0];
  EXPECT_EQ(read_run(dir, file).ground_truth_file, file);

  const auto est = io::read_tum_trajectory(dir / "trajectory.txt");
  const std::string ate_named = format_fixed(eval::evaluate_trajectory(gt, est).ate_rmse_m, 4);
  const std::string ate_given =
      format_fixed(eval::evaluate_trajectory(stretched, est).ate_rmse_m, 4);
  ASSERT_NE(ate_named, ate_given);
  ReportOptions options;
  options.ground_truth_file = file;
  const std::string html = build_report({dir}, options);
  EXPECT_TRUE(contains(html, "<td>" + ate_given + "</td>"));
  EXPECT_FALSE(contains(html, "<td>" + ate_named + "</td>"));
}

TEST_F(ReportOnWall, AGoneGroundTruthIsANoteNotAnError) {
  const auto dir = runs_->scratch() / "moved";
  std::filesystem::copy(runs_->run_dirs()[0], dir);
  std::ifstream in(dir / "summary.json");
  nlohmann::json summary = nlohmann::json::parse(in);
  summary["ground_truth"] = (runs_->scratch() / "nowhere" / "groundtruth.txt").string();
  std::ofstream(dir / "summary.json") << summary.dump();
  const RunRecord run = read_run(dir);
  EXPECT_FALSE(run.ground_truth.has_value());
  EXPECT_TRUE(contains(run.ground_truth_note, "nowhere")) << run.ground_truth_note;
  const std::string html = build_report({dir});
  EXPECT_TRUE(contains(html, "nowhere"));
  EXPECT_TRUE(contains(html, "(loop)"));  // EPEN of the estimate alone
}

TEST_F(ReportOnWall, ARunThatClosesLoopsHasTheirSectionAndTheirLinesOnThePlots) {
  EXPECT_TRUE(contains(build_report(runs_->run_dirs()), "No run closes loops"));
  // ekf-fr's run folder as a loop-closing run's: its loops.jsonl, one loop accepted.
  const auto lc = runs_->scratch() / "lc" / "ekf-fr-lc";
  std::filesystem::create_directories(lc.parent_path());
  std::filesystem::copy(runs_->run_dirs()[2], lc, std::filesystem::copy_options::recursive);
  nlohmann::json summary = nlohmann::json::parse(read_text_file(lc / "summary.json"));
  summary["method"] = "ekf-fr-lc";
  std::ofstream(lc / "summary.json") << summary.dump();
  const auto candidate = [](int earlier, int later, const char* reason, int inliers) {
    return nlohmann::json{{"earlier", 0},
                          {"later", 1},
                          {"earlier_step", earlier},
                          {"later_step", later},
                          {"reach_d2", 1.0},
                          {"matches", 40},
                          {"inliers", inliers},
                          {"inlier_rms_m", 0.012},
                          {"nis", 3.25},
                          {"accepted", std::string(reason) == "accepted"},
                          {"reason", reason}}
        .dump();
  };
  std::ofstream(lc / "loops.jsonl") << candidate(2, 25, "accepted", 33) << "\n"
                                    << candidate(3, 25, "too_few_matches", 0) << "\n"
                                    << candidate(4, 26, "nis", 21) << "\n"
                                    << candidate(2, 999, "accepted", 30) << "\n";  // no pose
  const RunRecord run = read_run(lc);
  ASSERT_TRUE(run.loops.has_value());
  ASSERT_EQ(run.loops->size(), 4u);
  EXPECT_EQ((*run.loops)[2].reason, "nis");
  EXPECT_EQ((*run.loops)[0].inliers, 33u);
  EXPECT_FALSE(read_run(runs_->run_dirs()[2]).loops.has_value());
  // What the trajectory plots draw: a segment per accepted loop that has both poses.
  const auto segments = accepted_loop_positions(run);
  ASSERT_EQ(segments.size(), 1u);
  EXPECT_EQ(segments[0].first, run.trajectory[2].T_world_cam.t);
  EXPECT_EQ(segments[0].second, run.trajectory[25].T_world_cam.t);

  EXPECT_FALSE(run.optimized_trajectory.has_value());
  // Its optimized trajectory, when it wrote one, is a line of its own on both views.
  std::filesystem::copy_file(lc / "trajectory.txt", lc / "trajectory_optimized.txt");
  ASSERT_TRUE(read_run(lc).optimized_trajectory.has_value());
  EXPECT_EQ(read_run(lc).optimized_trajectory->size(), run.trajectory.size());

  const std::string html = build_report({runs_->run_dirs()[0], lc});
  EXPECT_EQ(count_occurrences(html, ">ekf-fr-lc (optimized)</text>"), 2u);  // both legends
  EXPECT_FALSE(contains(html, "No run closes loops"));
  EXPECT_EQ(count_occurrences(html, ">loops · ekf-fr-lc</text>"), 2u);  // both views' legends
  // The outcomes: 4 candidates, 2 accepted, 1 too few matches, 0 ransac, ..., 1 NIS.
  EXPECT_TRUE(contains(html,
                       "<td>4</td><td>2</td><td>1</td><td>0</td><td>0</td><td>0</td>"
                       "<td>1</td></tr>"))
      << html;
  // The accepted loops by frame (the wall's steps are its frames), 1.2 cm RMS, NIS 3.25.
  EXPECT_TRUE(contains(html,
                       "<td>2</td><td>25</td><td>40</td><td>33</td><td>1.2</td>"
                       "<td>3.25</td></tr>"))
      << html;
  EXPECT_TRUE(contains(html, "<td>2</td><td>–</td><td>40</td><td>30</td>")) << html;

  std::ofstream(lc / "loops.jsonl") << "{\"earlier_step\": 1}\n";
  try {
    read_run(lc);
    FAIL() << "no error for a malformed loops.jsonl";
  } catch (const InputError& e) {
    EXPECT_TRUE(contains(e.what(), "loops.jsonl:1")) << e.what();
  }
}

TEST_F(ReportOnWall, WritesTheFile) {
  const auto out = runs_->scratch() / "out" / "report.html";
  write_report(runs_->run_dirs(), out, {.title = "wall <test>"});
  const std::string html = read_text_file(out);
  EXPECT_EQ(html.rfind("<!DOCTYPE html>", 0), 0u);
  EXPECT_TRUE(contains(html, "<h1>wall &lt;test&gt;</h1>"));
}

TEST(Report, BadRunFoldersAreInputErrorsNamingTheFile) {
  EXPECT_THROW(build_report({}), InputError);
  test::ScratchDir dir("report_bad");
  try {
    read_run(dir.path() / "missing");
    FAIL() << "no error for a missing folder";
  } catch (const InputError& e) {
    EXPECT_TRUE(contains(e.what(), "missing")) << e.what();
  }
  std::ofstream(dir.path() / "summary.json") << R"({"method": "vro"})";
  std::ofstream(dir.path() / "log.jsonl") << R"({"index": 0, "timestamp": 0.0})"
                                          << "\n"
                                          << "not json\n";
  try {
    read_run(dir.path());
    FAIL() << "no error for a malformed log";
  } catch (const InputError& e) {
    EXPECT_TRUE(contains(e.what(), "log.jsonl:2")) << e.what();
  }
}

}  // namespace
}  // namespace ekfslam::report
