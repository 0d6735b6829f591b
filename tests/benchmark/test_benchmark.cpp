// The benchmark runner on tiny generated datasets: which sequences it finds, which jobs it
// plans, and what its tables say.

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>

#include "ekfslam/benchmark/aggregate.hpp"
#include "ekfslam/benchmark/suite.hpp"
#include "ekfslam/benchmark/tables.hpp"
#include "ekfslam/core/error.hpp"
#include "support/test_data.hpp"
#include "support/wall_dataset.hpp"

namespace ekfslam::benchmark {
namespace {

namespace fs = std::filesystem;

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

// Slides 6 cm right over 4 frames and comes back: ground truth that ends where it starts.
io::Trajectory out_and_back() {
  io::Trajectory truth;
  for (int k = 0; k < 9; ++k) {
    core::Pose T;
    T.t = Vec3(0.015 * (k <= 4 ? k : 8 - k), 0.0, 0.0);
    truth.push_back({0.1 * k, T});
  }
  return truth;
}

// data/
//   loop/            9 frames, ground truth, a loop
//   more/wall/       6 frames, ground truth, not a loop
//   more/no_truth/   4 frames without ground truth
//   notes/           no dataset
class BenchmarkData : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new test::ScratchDir("benchmark_data");
    const fs::path data = dir_->path() / "data";
    test::write_wall_dataset(data / "loop", out_and_back());
    test::write_wall_dataset(data / "more" / "wall", 6);
    test::write_wall_dataset(data / "more" / "no_truth", 4);
    fs::remove(data / "more" / "no_truth" / "groundtruth.txt");
    fs::create_directories(data / "notes");
    std::ofstream(data / "notes" / "readme.txt") << "not a dataset\n";
  }
  static void TearDownTestSuite() { delete dir_; }
  static fs::path data() { return dir_->path() / "data"; }

  static test::ScratchDir* dir_;
};
test::ScratchDir* BenchmarkData::dir_ = nullptr;

TEST_F(BenchmarkData, FindsEveryDatasetBelowTheFolder) {
  const std::vector<Sequence> found = find_sequences(data());
  ASSERT_EQ(found.size(), 3u);
  EXPECT_EQ(found[0].name, "loop");
  EXPECT_EQ(found[1].name, "more/no_truth");
  EXPECT_EQ(found[2].name, "more/wall");
  EXPECT_EQ(found[0].format, "tof-folder");
  EXPECT_EQ(found[0].frames, 9u);
  EXPECT_TRUE(found[0].has_ground_truth);
  EXPECT_TRUE(found[0].is_loop);
  EXPECT_NEAR(found[0].gt_path_length_m, 0.12, 1e-9);
  EXPECT_NEAR(found[0].gt_loop_gap_m, 0.0, 1e-12);
  EXPECT_FALSE(found[1].has_ground_truth);
  EXPECT_FALSE(found[1].is_loop);
  EXPECT_TRUE(std::isnan(found[1].gt_path_length_m));
  EXPECT_TRUE(found[2].has_ground_truth);
  EXPECT_FALSE(found[2].is_loop);  // the wall trajectory slides away

  // The folder of one dataset is that one sequence, named after the folder.
  const std::vector<Sequence> one = find_sequences(data() / "more" / "wall" / "");
  ASSERT_EQ(one.size(), 1u);
  EXPECT_EQ(one[0].name, "wall");
}

TEST_F(BenchmarkData, ALinkedDatasetKeepsTheLinksName) {
  test::ScratchDir dir("benchmark_links");
  fs::create_directory_symlink(data() / "loop", dir.path() / "linked");
  const std::vector<Sequence> found = find_sequences(dir.path());
  ASSERT_EQ(found.size(), 1u);
  EXPECT_EQ(found[0].name, "linked");  // not a path out of the folder
}

TEST_F(BenchmarkData, AFolderWithoutDatasetsIsAnInputError) {
  EXPECT_THROW(find_sequences(data() / "notes"), InputError);
  EXPECT_THROW(find_sequences(data() / "missing"), InputError);
  EXPECT_THROW(find_sequences(data() / "notes" / "readme.txt"), InputError);
}

TEST(PlanJobs, SeededMethodsRunOncePerSeedBaselinesOnce) {
  const std::vector<Job> jobs = plan_jobs(2, {"vro", "cv-icp", "ekf-fr"}, 3);
  ASSERT_EQ(jobs.size(), 2u * (3 + 1 + 3));
  EXPECT_EQ(jobs[0].method, "vro");
  EXPECT_EQ(jobs[0].seed, 0u);
  EXPECT_EQ(jobs[2].seed, 2u);
  EXPECT_EQ(jobs[3].method, "cv-icp");
  EXPECT_FALSE(jobs[3].seed.has_value());
  EXPECT_EQ(jobs[7].sequence, 1u);
  EXPECT_THROW(plan_jobs(1, {"vro", "slam9000"}, 1), ConfigError);
  EXPECT_THROW(plan_jobs(1, {"vro"}, 0), ConfigError);
}

TEST(Statistic, IsTheMeanAndSampleStdOfTheDefinedValues) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const Statistic s = statistic({1.0, nan, 2.0, 3.0});
  EXPECT_EQ(s.n, 3u);
  EXPECT_DOUBLE_EQ(s.mean, 2.0);
  EXPECT_DOUBLE_EQ(s.std, 1.0);
  const Statistic one = statistic({4.0});
  EXPECT_DOUBLE_EQ(one.mean, 4.0);
  EXPECT_TRUE(std::isnan(one.std));
  EXPECT_EQ(statistic({nan}).n, 0u);
  EXPECT_EQ(format_statistic(s, 2), "2.00 (1.00)");
  EXPECT_EQ(format_statistic(one, 1), "4.0");
  EXPECT_EQ(format_statistic(Statistic{}, 3), "–");
}

// A run of `method` with ATE `ate`; with an optimized trajectory of ATE `optimized_ate`.
JobResult result_of(const std::string& method, double ate,
                    std::optional<double> optimized_ate = std::nullopt) {
  JobResult r;
  r.job = {0, method, 0};
  r.metrics = eval::TrajectoryMetrics{};
  r.metrics->ate_rmse_m = ate;
  r.nees = eval::TrajectoryNees{};
  r.nees->pose.median = 7.0;
  r.loop.loop_closure_error_m = 1.0;
  if (optimized_ate) {
    r.optimized_metrics = eval::TrajectoryMetrics{};
    r.optimized_metrics->ate_rmse_m = *optimized_ate;
    r.optimized_loop = eval::LoopMetrics{};
    r.optimized_loop->loop_closure_error_m = 0.01;
  }
  return r;
}

TEST(Aggregate, AnOptimizedTrajectoryIsARowOfItsOwnAfterItsMethod) {
  std::vector<Sequence> sequences(1);
  sequences[0].name = "loop";
  sequences[0].is_loop = true;
  const std::vector<MethodRow> rows =
      aggregate(sequences, {result_of("ekf-fr-lc", 0.2, 0.05), result_of("vro", 0.3),
                            result_of("ekf-fr-lc", 0.4, 0.07)});
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[0].method, "ekf-fr-lc");
  EXPECT_EQ(rows[1].method, optimized_row_name("ekf-fr-lc"));
  EXPECT_EQ(rows[1].method, "ekf-fr-lc (optimized)");
  EXPECT_EQ(rows[2].method, "vro");
  EXPECT_DOUBLE_EQ(rows[0].ate_rmse_m.mean, 0.3);
  EXPECT_DOUBLE_EQ(rows[1].ate_rmse_m.mean, 0.06);
  EXPECT_EQ(rows[1].runs, 2u);
  EXPECT_DOUBLE_EQ(rows[0].loop_gap_m.mean, 1.0);
  EXPECT_DOUBLE_EQ(rows[1].loop_gap_m.mean, 0.01);
  EXPECT_DOUBLE_EQ(rows[0].nees_median.mean, 7.0);
  EXPECT_EQ(rows[1].nees_median.n, 0u);  // the optimized poses have no covariance
}

class RealSuite : public BenchmarkData {
 protected:
  static void SetUpTestSuite() {
    BenchmarkData::SetUpTestSuite();
    out_ = new test::ScratchDir("benchmark_out");
    SuiteOptions options;
    options.data_dir = data();
    options.methods = {"vro", "cv-rgbd-icp"};
    options.runs = 2;
    options.parallel_jobs = 2;
    options.out_dir = out_->path() / "bench";
    report_ = new SuiteReport(
        run_suite("real", options,
                  [](const Sequence&, const JobResult&, std::size_t finished, std::size_t total) {
                    ++callbacks_;
                    EXPECT_LE(finished, total);
                  }));
  }
  static void TearDownTestSuite() {
    delete report_;
    delete out_;
    BenchmarkData::TearDownTestSuite();
  }

  static test::ScratchDir* out_;
  static SuiteReport* report_;
  static int callbacks_;
};
test::ScratchDir* RealSuite::out_ = nullptr;
SuiteReport* RealSuite::report_ = nullptr;
int RealSuite::callbacks_ = 0;

TEST_F(RealSuite, RunsEveryMethodOnEverySequence) {
  const SuiteReport& r = *report_;
  EXPECT_EQ(r.suite, "real");
  ASSERT_EQ(r.sequences.size(), 3u);
  ASSERT_EQ(r.jobs.size(), 3u * (2 + 1));
  EXPECT_EQ(callbacks_, 9);
  EXPECT_EQ(r.failed_jobs(), 0u);
  EXPECT_GT(r.wall_s, 0.0);
  ASSERT_EQ(r.rows.size(), 6u);
  for (const JobResult& job : r.results) {
    EXPECT_TRUE(fs::exists(job.run_dir / "trajectory.txt")) << job.run_dir;
    EXPECT_TRUE(fs::exists(job.run_dir / "summary.json")) << job.run_dir;
  }
  EXPECT_TRUE(fs::exists(out_->path() / "bench" / "runs" / "more" / "wall" / "vro-seed1"));
  EXPECT_TRUE(fs::exists(out_->path() / "bench" / "runs" / "loop" / "cv-rgbd-icp"));
}

TEST_F(RealSuite, RowsAreTheMeanAndStdOfTheirRuns) {
  const SuiteReport& r = *report_;
  const MethodRow& vro = r.rows[0];  // loop, vro
  EXPECT_EQ(vro.method, "vro");
  EXPECT_EQ(r.sequences[vro.sequence].name, "loop");
  EXPECT_EQ(vro.runs, 2u);
  std::vector<double> ate;
  for (const JobResult& job : r.results) {
    if (job.job.sequence == vro.sequence && job.job.method == "vro") {
      ASSERT_TRUE(job.metrics);
      ate.push_back(job.metrics->ate_rmse_m);
    }
  }
  ASSERT_EQ(ate.size(), 2u);
  EXPECT_DOUBLE_EQ(vro.ate_rmse_m.mean, 0.5 * (ate[0] + ate[1]));
  EXPECT_NEAR(vro.ate_rmse_m.std, std::abs(ate[0] - ate[1]) / std::sqrt(2.0), 1e-12);
  EXPECT_EQ(vro.epen_pct.n, 2u);  // a loop
  EXPECT_EQ(vro.resets.n, 0u);    // not an EKF method
  EXPECT_LT(vro.ate_rmse_m.mean, 0.05);

  const MethodRow& baseline = r.rows[1];
  EXPECT_EQ(baseline.method, "cv-rgbd-icp");
  EXPECT_EQ(baseline.runs, 1u);
  EXPECT_TRUE(std::isnan(baseline.ate_rmse_m.std));

  const MethodRow& no_truth = r.rows[2];  // more/no_truth, vro: timing only
  EXPECT_EQ(r.sequences[no_truth.sequence].name, "more/no_truth");
  EXPECT_EQ(no_truth.ate_rmse_m.n, 0u);
  EXPECT_EQ(no_truth.ms_per_frame.n, 2u);
  EXPECT_GT(no_truth.cpu_ms_per_frame.mean, 0.0);
  // One thread: its CPU time cannot exceed the wall time it ran for.
  EXPECT_LE(no_truth.cpu_ms_per_frame.mean, no_truth.ms_per_frame.mean * 1.01);
  EXPECT_EQ(no_truth.loop_gap_m.n, 2u);
  EXPECT_EQ(r.rows[4].epen_pct.n, 0u);  // more/wall is not a loop
  EXPECT_EQ(r.rows[4].ate_rmse_m.n, 2u);
}

TEST_F(RealSuite, WritesTheMarkdownCsvAndJsonTables) {
  const SuiteReport& r = *report_;
  ASSERT_EQ(r.files.size(), 3u);
  const std::string md = test::read_text_file(out_->path() / "bench" / "table.md");
  EXPECT_TRUE(contains(md, "suite `real`")) << md;
  EXPECT_TRUE(contains(md, "| loop | tof-folder | 9 | yes | 0.12 | 0.00 | yes |")) << md;
  EXPECT_TRUE(contains(md, "| more/no_truth | tof-folder | 4 | no | – | – | no |")) << md;
  const std::string vro_row = "| loop | vro | 2 | " + format_statistic(r.rows[0].ate_rmse_m, 4);
  EXPECT_TRUE(contains(md, vro_row)) << md;
  EXPECT_TRUE(contains(md, "| more/no_truth | cv-rgbd-icp | 1 | – | – | – | – |")) << md;
  EXPECT_TRUE(contains(md, "wall time")) << md;
  EXPECT_FALSE(contains(md, "Failed runs")) << md;

  const std::string csv = test::read_text_file(out_->path() / "bench" / "table.csv");
  std::istringstream lines(csv);
  std::string header, line;
  std::getline(lines, header);
  EXPECT_EQ(
      header.rfind("sequence,method,seeded,runs,failed_runs,frames,ate_rmse_m,ate_rmse_m_std", 0),
      0u)
      << header;
  std::vector<std::string> rows;
  while (std::getline(lines, line)) {
    rows.push_back(line);
  }
  ASSERT_EQ(rows.size(), 6u);
  EXPECT_EQ(rows[2].rfind("more/no_truth,vro,true,2,0,4,,,", 0), 0u) << rows[2];

  const auto json =
      nlohmann::json::parse(test::read_text_file(out_->path() / "bench" / "results.json"));
  EXPECT_EQ(json["suite"], "real");
  EXPECT_EQ(json["runs"], 2);
  EXPECT_EQ(json["sequences"].size(), 3u);
  ASSERT_EQ(json["jobs"].size(), 9u);
  EXPECT_EQ(json["jobs"][0]["seed"], 0);
  EXPECT_TRUE(json["jobs"][2]["seed"].is_null());  // the baseline
  EXPECT_DOUBLE_EQ(json["jobs"][0]["metrics"]["ate_rmse_m"].get<double>(),
                   r.results[0].metrics->ate_rmse_m);
  ASSERT_EQ(json["rows"].size(), 6u);
  EXPECT_DOUBLE_EQ(json["rows"][0]["ate_rmse_m"]["mean"].get<double>(), r.rows[0].ate_rmse_m.mean);
  EXPECT_TRUE(json["rows"][2]["ate_rmse_m"]["mean"].is_null());
  EXPECT_GT(json["wall_time_s"].get<double>(), 0.0);
}

TEST_F(BenchmarkData, AFailingRunIsReportedNotThrown) {
  // Ground truth 100 s away from the frames: no pose pairs, so the evaluation fails.
  test::ScratchDir dir("benchmark_failing");
  io::Trajectory shifted = out_and_back();
  test::write_wall_dataset(dir.path() / "data" / "shifted", shifted);
  for (io::StampedPose& pose : shifted) {
    pose.timestamp += 100.0;
  }
  io::write_tum_trajectory(dir.path() / "data" / "shifted" / "groundtruth.txt", shifted);
  SuiteOptions options;
  options.data_dir = dir.path() / "data";
  options.methods = {"cv-icp"};
  options.runs = 1;
  options.out_dir = dir.path() / "out";
  const SuiteReport r = run_suite("real", options);
  EXPECT_EQ(r.failed_jobs(), 1u);
  ASSERT_EQ(r.rows.size(), 1u);
  EXPECT_EQ(r.rows[0].failed_runs, 1u);
  ASSERT_EQ(r.rows[0].errors.size(), 1u);
  const std::string md = test::read_text_file(dir.path() / "out" / "table.md");
  EXPECT_TRUE(contains(md, "| shifted | cv-icp | 0 of 1 |")) << md;
  EXPECT_TRUE(contains(md, "## Failed runs")) << md;
}

TEST(RunSuite, BadOptionsAreConfigErrors) {
  SuiteOptions options;
  options.out_dir = "/tmp/unused";
  EXPECT_THROW(run_suite("paper-table9", options), ConfigError);
  EXPECT_THROW(run_suite("real", options), ConfigError);  // no --data
  options.data_dir = "/tmp";
  options.methods = {"slam9000"};
  try {
    run_suite("real", options);
    FAIL() << "no exception";
  } catch (const ConfigError& e) {
    EXPECT_TRUE(contains(e.what(), "slam9000")) << e.what();
    EXPECT_TRUE(contains(e.what(), "cv-fast-icp")) << e.what();
  }
  options.methods = {};
  options.runs = 0;
  EXPECT_THROW(run_suite("real", options), ConfigError);
}

}  // namespace
}  // namespace ekfslam::benchmark
