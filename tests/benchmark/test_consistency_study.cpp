// The Monte-Carlo consistency study end to end on three short runs: its files, finite NEES,
// a plausible NEES for the never-reset ekf, and results independent of the worker count.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <string>

#include "ekfslam/benchmark/consistency_study.hpp"
#include "ekfslam/core/error.hpp"
#include "support/test_data.hpp"

namespace ekfslam::benchmark {
namespace {

namespace fs = std::filesystem;

ConsistencyStudyOptions small_study(std::size_t workers) {
  ConsistencyStudyOptions options;
  options.runs = 3;
  options.steps = 20;
  options.seed = 300;
  options.workers = workers;
  return options;
}

const ConsistencyStudy& study() {
  static const ConsistencyStudy s = run_consistency_study(small_study(2));
  return s;
}

TEST(ConsistencyStudy, HasTheThreeVariantsAndFiniteNeesAtEveryStep) {
  const ConsistencyStudy& s = study();
  ASSERT_EQ(s.variants.size(), 3u);
  EXPECT_EQ(s.variants[0].variant.name, "ekf");
  EXPECT_EQ(s.variants[1].variant.name, "ekf-fr-paper");
  EXPECT_EQ(s.variants[2].variant.name, "ekf-fr-exact");
  EXPECT_GT(s.mean_keypoints, 100.0);
  // 95 % bounds of the average of 3 χ²(6): χ²₁₈(0.025)/3 and χ²₁₈(0.975)/3.
  EXPECT_NEAR(s.lower_bound, 8.2307 / 3.0, 1e-3);
  EXPECT_NEAR(s.upper_bound, 31.5264 / 3.0, 1e-3);
  for (const VariantConsistency& v : s.variants) {
    ASSERT_EQ(v.nees.size(), 3u);
    ASSERT_EQ(v.mean_nees.size(), 20u);
    for (const auto& run : v.nees) {
      ASSERT_EQ(run.size(), 20u);
      for (const double nees : run) {
        EXPECT_TRUE(std::isfinite(nees)) << v.variant.name;
        EXPECT_GE(nees, 0.0);
      }
    }
    EXPECT_NEAR(v.fraction_inside + v.fraction_above + v.fraction_below, 1.0, 1e-12);
    EXPECT_EQ(v.vro_failures, 0u) << v.variant.name;
    EXPECT_LT(v.final_position_error_m, 0.1) << v.variant.name;  // 60 cm driven
  }
  EXPECT_EQ(s.variants[0].total_resets(), 0u);  // ekf never resets
}

// Loose but failable: with the covariance a tenth of what it should be (or the pose error
// ten times larger) the NEES would be ~10× its dof. Measured for these 3 runs: see the
// recorded property.
TEST(ConsistencyStudy, TheEkfAverageNeesIsOfTheOrderOfItsDof) {
  const VariantConsistency& ekf = study().variants[0];
  RecordProperty("ekf_average_nees", std::to_string(ekf.average_nees));
  RecordProperty("ekf_median_nees", std::to_string(ekf.median_nees));
  EXPECT_GT(ekf.average_nees, 6.0 / 5.0);
  EXPECT_LT(ekf.average_nees, 6.0 * 5.0);
}

TEST(ConsistencyStudy, ResultsDoNotDependOnTheWorkerCount) {
  const ConsistencyStudy one = run_consistency_study(small_study(1));
  const ConsistencyStudy& two = study();
  for (std::size_t i = 0; i < one.variants.size(); ++i) {
    EXPECT_EQ(one.variants[i].nees, two.variants[i].nees) << one.variants[i].variant.name;
    EXPECT_EQ(one.variants[i].resets_per_run, two.variants[i].resets_per_run);
  }
}

TEST(ConsistencyStudy, WritesTheCsvSummaryAndPlot) {
  test::ScratchDir dir("consistency_study");
  const fs::path out = dir.path() / "out";
  const auto files = write_consistency_study(study(), out);
  ASSERT_EQ(files.size(), 4u);
  for (const auto& f : files) {
    EXPECT_TRUE(fs::is_regular_file(f)) << f;
  }
  const std::string csv = test::read_text_file(out / "nees.csv");
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "step,lower_bound,upper_bound,mean_nees_ekf,resets_ekf,mean_nees_ekf-fr-paper,"
            "resets_ekf-fr-paper,mean_nees_ekf-fr-exact,resets_ekf-fr-exact");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 21);  // header + 20 steps
  const nlohmann::json summary = nlohmann::json::parse(test::read_text_file(out / "summary.json"));
  EXPECT_EQ(summary["runs"], 3);
  ASSERT_EQ(summary["variants"].size(), 3u);
  EXPECT_EQ(summary["variants"][2]["consistency_bounds"], "exact");
  EXPECT_EQ(summary["variants"][0]["resets_per_run"].size(), 3u);
  const std::string summary_csv = test::read_text_file(out / "summary.csv");
  EXPECT_EQ(std::count(summary_csv.begin(), summary_csv.end(), '\n'), 4);
  const std::string svg = test::read_text_file(out / "nees.svg");
  EXPECT_EQ(svg.rfind("<svg", 0), 0u);
  EXPECT_NE(svg.find("ekf-fr-exact"), std::string::npos);
  EXPECT_NE(svg.find("95 % bounds"), std::string::npos);
  const std::string table = consistency_table(study());
  EXPECT_NE(table.find("ekf-fr-paper"), std::string::npos);
}

TEST(ConsistencyStudy, RejectsZeroRunsOrSteps) {
  ConsistencyStudyOptions options = small_study(1);
  options.runs = 0;
  EXPECT_THROW(run_consistency_study(options), ConfigError);
  options = small_study(1);
  options.steps = 0;
  EXPECT_THROW(run_consistency_study(options), ConfigError);
}

}  // namespace
}  // namespace ekfslam::benchmark
