// Every user mistake reachable from the command line gets a clear error: a non-zero exit
// code and a message that names what is wrong and what to do instead.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <string>

#include "cli_runner.hpp"
#include "ekfslam/io/tof_folder_writer.hpp"
#include "ekfslam/sim/wall_scene.hpp"
#include "support/test_data.hpp"
#include "support/wall_dataset.hpp"

namespace ekfslam::test {
namespace {

namespace fs = std::filesystem;

// The exit code of an error found while running (`ekfslam: error: ...`); a misused option
// exits with CLI11's own non-zero code, and 2 is an internal error.
constexpr int kUserError = 1;

/// Expects a failure whose message holds every one of `needles`.
void expect_error(const CliResult& r, std::initializer_list<const char*> needles) {
  EXPECT_NE(r.exit_code, 0) << r.output;
  EXPECT_NE(r.exit_code, 2) << "an internal error, not a user error:\n" << r.output;
  for (const char* needle : needles) {
    EXPECT_TRUE(contains(r.output, needle)) << "'" << needle << "' missing from:\n" << r.output;
  }
}

class CliMistakes : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new ScratchDir("cli_mistakes");
    write_wall_dataset(data(), 3);
    io::write_tof_folder(no_truth(), sim::sr4000_nominal_intrinsics(), camera::RangeType::radial,
                         render_wall_frames(sim::wall_trajectory(2)));
  }
  static void TearDownTestSuite() { delete dir_; }

  static fs::path data() { return dir_->path() / "wall"; }
  static fs::path no_truth() { return dir_->path() / "no_truth"; }
  static fs::path truth() { return data() / "groundtruth.txt"; }
  static fs::path path(const std::string& name) { return dir_->path() / name; }
  static std::string run_args(const std::string& more) {
    return "run " + data().string() + " --out " + path("out").string() + " " + more;
  }
  static fs::path write(const std::string& name, const std::string& text) {
    std::ofstream(path(name)) << text;
    return path(name);
  }

  static ScratchDir* dir_;
};
ScratchDir* CliMistakes::dir_ = nullptr;

TEST_F(CliMistakes, AnUnknownMethodListsTheKnownOnes) {
  expect_error(run_cli(run_args("--method slam")), {"--method", "slam", "vro", "ekf-fr"});
}

TEST_F(CliMistakes, WrongOptionValuesNameTheOptionAndItsRule) {
  expect_error(run_cli(run_args("--threads 999")), {"--threads", "999", "not in range 0 to 256"});
  expect_error(run_cli(run_args("--seed x")), {"--seed", "x"});
  expect_error(run_cli("info " + data().string() + " --format kinect"),
               {"--format", "kinect", "tof-folder"});
  expect_error(run_cli("eval --est " + truth().string() + " --max-dt 0"),
               {"--max-dt", "not in range"});
  expect_error(run_cli(run_args("--bogus")), {"--bogus", "--help"});
  expect_error(run_cli("run " + data().string()), {"--out", "required"});
}

TEST_F(CliMistakes, AnOutputFolderThatCannotBeWrittenIsNamed) {
  const fs::path file = write("a_file", "x");
  const CliResult over_file = run_cli("run " + data().string() + " --out " + file.string());
  EXPECT_EQ(over_file.exit_code, kUserError) << over_file.output;
  expect_error(over_file, {"cannot create the output folder", "a_file", "give --out a folder"});

  const CliResult under_file =
      run_cli("run " + data().string() + " --out " + (file / "out").string());
  EXPECT_EQ(under_file.exit_code, kUserError) << under_file.output;
  expect_error(under_file, {"output folder", "give --out a folder"});

  const fs::path blocked = path("blocked");
  fs::create_directories(blocked / "log.jsonl");  // a folder where the log must go
  const CliResult log = run_cli("run " + data().string() + " --out " + blocked.string());
  EXPECT_EQ(log.exit_code, kUserError) << log.output;
  expect_error(log, {"log.jsonl", "give --out a folder you can write"});
}

TEST_F(CliMistakes, AMissingDatasetIsNamedAndNothingIsWritten) {
  const fs::path out = path("never");
  const CliResult r = run_cli("run /nonexistent/ekfslam/data --out " + out.string());
  EXPECT_EQ(r.exit_code, kUserError) << r.output;
  expect_error(r, {"/nonexistent/ekfslam/data", "does not exist", "give the folder"});
  EXPECT_FALSE(fs::exists(out));
  expect_error(run_cli("info " + truth().string()), {"is a file, not a folder"});
}

TEST_F(CliMistakes, BadFrameRangesSayWhatTheyExpect) {
  for (const char* frames : {"abc", "1:2:3", "-1:", ":0", "5:2", "x:3"}) {
    const CliResult r = run_cli(run_args(std::string("--frames ") + frames));
    EXPECT_EQ(r.exit_code, kUserError) << frames << "\n" << r.output;
    expect_error(r, {"--frames", frames});
  }
  const CliResult beyond = run_cli(run_args("--frames 100:"));
  EXPECT_EQ(beyond.exit_code, kUserError) << beyond.output;
  expect_error(beyond, {"frame 100", "3 frames", "start --frames below 3"});
  EXPECT_FALSE(fs::exists(path("out"))) << "a failed run created its output folder";
}

TEST_F(CliMistakes, BadConfigurationFilesNameTheFileAndTheKey) {
  expect_error(run_cli(run_args("--config " + path("missing.yaml").string())),
               {"--config", "missing.yaml"});
  const struct {
    const char* name;
    const char* text;
    const char* message;
  } cases[] = {
      {"not_yaml.yaml", "ransac: [1,\n", "not valid YAML"},
      {"unknown.yaml", "ransac:\n  min_inlier: 8\n", "'ransac.min_inlier' is not a configuration"},
      {"type.yaml", "ransac:\n  min_inliers: many\n", "'ransac.min_inliers' must be an integer"},
      {"range.yaml", "matching:\n  ratio: 2\n", "'matching.ratio' must be in [1e-06, 1]"},
      {"section.yaml", "features: 3\n", "'features' must be a mapping"},
      {"list.yaml", "- 1\n", "must be a mapping of sections"},
  };
  for (const auto& c : cases) {
    const fs::path file = write(c.name, c.text);
    for (const std::string& command :
         {run_args("--config " + file.string()), "config --dump --config " + file.string(),
          "info " + data().string() + " --config " + file.string()}) {
      const CliResult r = run_cli(command);
      EXPECT_EQ(r.exit_code, kUserError) << command << "\n" << r.output;
      expect_error(r, {c.name, c.message});
    }
  }
}

TEST_F(CliMistakes, EvalOnADatasetWithoutGroundTruthSaysWhatToGive) {
  const CliResult r = run_cli("eval --gt " + no_truth().string() + " --est " + truth().string());
  EXPECT_EQ(r.exit_code, kUserError) << r.output;
  expect_error(
      r, {"no_truth", "has no ground truth", "give --gt a TUM trajectory file", "leave --gt out"});
  // A dataset folder with ground truth is fine, and so is its ground-truth file.
  for (const fs::path& gt : {data(), truth()}) {
    const CliResult ok = run_cli("eval --gt " + gt.string() + " --est " + truth().string());
    EXPECT_EQ(ok.exit_code, 0) << ok.output;
    EXPECT_TRUE(contains(ok.output, "ATE rmse")) << ok.output;
  }
}

TEST_F(CliMistakes, EvalNamesAMissingOrMalformedTrajectory) {
  expect_error(run_cli("eval --est " + path("none.txt").string()), {"--est", "none.txt"});
  const fs::path bad = write("bad_est.txt", "# estimate\n0 1 2\n");
  const CliResult r = run_cli("eval --gt " + truth().string() + " --est " + bad.string());
  EXPECT_EQ(r.exit_code, kUserError) << r.output;
  expect_error(r, {"bad_est.txt:2", "expected 8 fields", "timestamp tx ty tz qx qy qz qw"});
  expect_error(run_cli("eval --gt " + path("nowhere").string() + " --est " + truth().string()),
               {"--gt", "nowhere"});
}

// Without the fixture: the study needs no dataset.
TEST(CliMistakesConsistency, ConsistencyOptionsAreChecked) {
  const ScratchDir dir("cli_mistakes_consistency");
  const auto write = [&](const std::string& name, const std::string& text) {
    std::ofstream(dir.path() / name) << text;
    return dir.path() / name;
  };
  const std::string out = " --out " + (dir.path() / "consistency").string();
  expect_error(run_cli("consistency --runs 2"), {"--out", "required"});
  expect_error(run_cli("consistency --runs 0" + out), {"--runs", "not in range"});
  expect_error(run_cli("consistency --steps 0" + out), {"--steps", "not in range"});
  expect_error(run_cli("consistency --jobs 999" + out), {"--jobs", "999", "not in range"});
  expect_error(run_cli("consistency --noise-scale 0" + out), {"--noise-scale", "not in range"});
  expect_error(run_cli("consistency --seed x" + out), {"--seed", "x"});
  expect_error(run_cli("consistency --config " + (dir.path() / "missing.yaml").string() + out),
               {"--config", "missing.yaml"});
  const fs::path unknown = write("consistency_unknown.yaml", "ransac:\n  min_inlier: 8\n");
  const CliResult bad_config = run_cli("consistency --config " + unknown.string() + out);
  EXPECT_EQ(bad_config.exit_code, kUserError) << bad_config.output;
  expect_error(bad_config, {"consistency_unknown.yaml", "'ransac.min_inlier' is not a"});
  EXPECT_FALSE(fs::exists(dir.path() / "consistency" / "nees.csv"));
  // An output folder that cannot be made is named before the study runs.
  const fs::path file = write("consistency_file", "x");
  const CliResult over_file = run_cli("consistency --runs 50 --out " + file.string());
  EXPECT_EQ(over_file.exit_code, kUserError) << over_file.output;
  expect_error(over_file, {"cannot create the output folder", "consistency_file"});
}

}  // namespace
}  // namespace ekfslam::test
