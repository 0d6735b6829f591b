// The command line as a user meets it: exit codes and messages of the `ekfslam` binary.

#include <gtest/gtest.h>

#include <fstream>
#include <iterator>
#include <string>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include "cli_runner.hpp"
#include "ekfslam/io/tof_folder_writer.hpp"
#include "support/test_data.hpp"
#include "support/wall_dataset.hpp"

namespace ekfslam {
namespace {

using Result = test::CliResult;
using test::contains;

Result run(const std::string& args) {
  return test::run_cli(args);
}

TEST(Cli, HelpListsTheSubcommands) {
  const Result r = run("--help");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(contains(r.output, "info")) << r.output;
  EXPECT_TRUE(contains(r.output, "config")) << r.output;
  EXPECT_TRUE(contains(r.output, "report")) << r.output;
  EXPECT_EQ(run("info --help").exit_code, 0);
  EXPECT_EQ(run("config --help").exit_code, 0);
  EXPECT_TRUE(contains(r.output, "benchmark")) << r.output;
  EXPECT_EQ(run("benchmark --help").exit_code, 0);
  EXPECT_TRUE(contains(r.output, "consistency")) << r.output;
  EXPECT_EQ(run("consistency --help").exit_code, 0);
}

TEST(Cli, NoOrUnknownSubcommandIsAnError) {
  EXPECT_NE(run("").exit_code, 0);
  const Result r = run("fly");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_TRUE(contains(r.output, "fly")) << r.output;
}

TEST(Cli, InfoOnAMissingPathSaysSo) {
  const Result r = run("info /nonexistent/ekfslam/dataset");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_TRUE(contains(r.output, "error")) << r.output;
  EXPECT_TRUE(contains(r.output, "/nonexistent/ekfslam/dataset")) << r.output;
}

TEST(Cli, InfoOnAFolderOfNoKnownFormatListsTheFormats) {
  test::ScratchDir dir("cli_unknown");
  std::ofstream(dir.path() / "notes.txt") << "nothing here\n";
  const Result r = run("info " + dir.path().string());
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_TRUE(contains(r.output, "tum")) << r.output;
  EXPECT_TRUE(contains(r.output, "sr4000")) << r.output;
}

TEST(Cli, InfoPrintsTheFactsOfAToFFolder) {
  test::ScratchDir dir("cli_info");
  camera::CameraIntrinsics K;
  K.width = 8;
  K.height = 6;
  K.fx = K.fy = 10.0;
  K.cx = 3.5;
  K.cy = 2.5;
  std::vector<io::Frame> frames;
  io::Trajectory truth;
  for (int k = 0; k < 3; ++k) {
    io::Frame f{camera::PinholeCamera(K)};
    f.timestamp = 0.5 * k;
    f.intensity = cv::Mat(K.height, K.width, CV_16UC1, cv::Scalar(1000));
    f.range = cv::Mat(K.height, K.width, CV_32FC1, cv::Scalar(2.0));
    frames.push_back(f);
    core::Pose T;
    T.t = Vec3(0.0, 0.0, 1.5 * k);
    truth.push_back({f.timestamp, T});
  }
  const auto data = dir.path() / "tof";
  io::write_tof_folder(data, K, camera::RangeType::radial, frames, truth);

  const Result r = run("info " + data.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(contains(r.output, "tof-folder")) << r.output;
  EXPECT_TRUE(contains(r.output, "frames:       3")) << r.output;
  EXPECT_TRUE(contains(r.output, "8 x 6")) << r.output;
  EXPECT_TRUE(contains(r.output, "duration 1.000 s")) << r.output;
  EXPECT_TRUE(contains(r.output, "path length 3.000 m")) << r.output;
}

TEST(Cli, WrongOptionValuesAreRejectedByName) {
  test::ScratchDir dir("cli_badopt");
  const Result fmt = run("info " + dir.path().string() + " --format kinect");
  EXPECT_NE(fmt.exit_code, 0);
  EXPECT_TRUE(contains(fmt.output, "--format")) << fmt.output;
  const Result scale = run("info " + dir.path().string() + " --depth-scale -3");
  EXPECT_NE(scale.exit_code, 0);
  EXPECT_TRUE(contains(scale.output, "--depth-scale")) << scale.output;
  const Result noise = run("simulate --scenario paper-indoor-6 --frames 2 --noise-scale 0 --out " +
                           (dir.path() / "sim").string());
  EXPECT_NE(noise.exit_code, 0);
  EXPECT_TRUE(contains(noise.output, "--noise-scale")) << noise.output;
}

TEST(Cli, SimulateScalesTheSensorNoise) {
  test::ScratchDir dir("cli_simulate_noise");
  const Result r =
      run("simulate --scenario paper-indoor-6 --frames 2 --noise-scale 3 --quiet --out " +
          (dir.path() / "noisy").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(contains(r.output, "sensor noise x3")) << r.output;
  EXPECT_TRUE(std::filesystem::exists(dir.path() / "noisy" / "groundtruth.txt"));
}

TEST(Cli, RunThenEvalOnASimulatedSequence) {
  test::ScratchDir dir("cli_run");
  const auto data = dir.path() / "wall";
  test::write_wall_dataset(data, 6);
  for (const char* method : {"ekf", "ekf-fr"}) {
    const auto method_out = dir.path() / method;
    const Result r =
        run("run " + data.string() + " --method " + method + " --out " + method_out.string());
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_TRUE(contains(r.output, "resets")) << r.output;
    std::ifstream summary(method_out / "summary.json");
    const std::string text((std::istreambuf_iterator<char>(summary)),
                           std::istreambuf_iterator<char>());
    EXPECT_TRUE(contains(text, "\"resets\"")) << text;
    EXPECT_TRUE(contains(text, "\"mean_map_size\"")) << text;
    EXPECT_TRUE(std::filesystem::exists(method_out / "log.jsonl"));
    EXPECT_TRUE(std::filesystem::exists(method_out / "trajectory.txt"));
  }
  const auto out = dir.path() / "out";
  const Result run_result =
      run("run " + data.string() + " --method vro --seed 1 --out " + out.string());
  ASSERT_EQ(run_result.exit_code, 0) << run_result.output;
  EXPECT_TRUE(contains(run_result.output, "6 frames")) << run_result.output;
  EXPECT_TRUE(contains(run_result.output, "pose_covariance.txt")) << run_result.output;
  for (const char* file : {"trajectory.txt", "pose_covariance.txt", "log.jsonl", "summary.json"}) {
    EXPECT_TRUE(std::filesystem::exists(out / file)) << file;
  }
  const Result eval = run("eval --gt " + (data / "groundtruth.txt").string() + " --est " +
                          (out / "trajectory.txt").string() + " --json");
  ASSERT_EQ(eval.exit_code, 0) << eval.output;
  for (const char* key : {"ate_rmse_m", "rpe_trans_rmse_m_per_s", "rpe_rot_rmse_deg_per_s",
                          "epen_pct", "path_length_m", "pairs"}) {
    EXPECT_TRUE(contains(eval.output, key)) << key << "\n" << eval.output;
  }
  // The run's pose covariances give the NEES of its poses.
  const std::string with_cov = "eval --gt " + (data / "groundtruth.txt").string() + " --est " +
                               (out / "trajectory.txt").string() + " --cov " +
                               (out / "pose_covariance.txt").string();
  const Result nees = run(with_cov);
  ASSERT_EQ(nees.exit_code, 0) << nees.output;
  EXPECT_TRUE(contains(nees.output, "NEES pose:")) << nees.output;
  EXPECT_TRUE(contains(nees.output, "5 poses with a covariance (1 not positive definite"))
      << nees.output;
  EXPECT_TRUE(contains(nees.output, "jumps:")) << nees.output;
  const Result nees_json = run(with_cov + " --json");
  ASSERT_EQ(nees_json.exit_code, 0) << nees_json.output;
  EXPECT_TRUE(contains(nees_json.output, "\"inside_fraction\"")) << nees_json.output;
  EXPECT_TRUE(contains(nees_json.output, "\"translation_jumps\"")) << nees_json.output;
  const Result no_gt = run("eval --est " + (out / "trajectory.txt").string() + " --cov " +
                           (out / "pose_covariance.txt").string());
  EXPECT_EQ(no_gt.exit_code, 1) << no_gt.output;
  EXPECT_TRUE(contains(no_gt.output, "--cov needs --gt")) << no_gt.output;
}

TEST(Cli, RunAndEvalMistakesAreNamed) {
  test::ScratchDir dir("cli_run_bad");
  const auto data = dir.path() / "wall";
  test::write_wall_dataset(data, 3);
  const Result method =
      run("run " + data.string() + " --method slam --out " + (dir.path() / "o").string());
  EXPECT_NE(method.exit_code, 0);
  EXPECT_TRUE(contains(method.output, "--method")) << method.output;
  const Result frames =
      run("run " + data.string() + " --frames 5:2 --out " + (dir.path() / "o").string());
  EXPECT_EQ(frames.exit_code, 1) << frames.output;
  EXPECT_TRUE(contains(frames.output, "--frames")) << frames.output;
  std::ofstream(dir.path() / "file") << "x";
  const Result out = run("run " + data.string() + " --out " + (dir.path() / "file" / "o").string());
  EXPECT_EQ(out.exit_code, 1) << out.output;
  EXPECT_TRUE(contains(out.output, "output folder")) << out.output;
  const Result no_gt = run("eval --gt " + (dir.path() / "missing.txt").string() + " --est " +
                           (data / "groundtruth.txt").string());
  EXPECT_NE(no_gt.exit_code, 0);
  EXPECT_TRUE(contains(no_gt.output, "missing.txt")) << no_gt.output;
}

TEST(Cli, RunAcceptsTheBaselines) {
  test::ScratchDir dir("cli_run_baseline");
  const auto data = dir.path() / "wall";
  test::write_wall_dataset(data, 4);
  const auto out = dir.path() / "out";
  const Result r = run("run " + data.string() + " --method cv-rgbd-icp --out " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(contains(r.output, "cv-rgbd-icp: 4 frames")) << r.output;
  std::ifstream log(out / "log.jsonl");
  const std::string text((std::istreambuf_iterator<char>(log)), std::istreambuf_iterator<char>());
  EXPECT_TRUE(contains(text, "\"odometry\"")) << text;
}

TEST(Cli, RunWithLoopClosureWritesItsFilesAndItsMapFromTheOptimizedPoses) {
  EKFSLAM_REQUIRE_LOOP_CLOSURE();
  test::ScratchDir dir("cli_run_loop");
  const auto data = dir.path() / "wall";
  test::write_wall_dataset(data, 8);
  const auto out = dir.path() / "out";
  const Result r = run("run " + data.string() + " --method ekf-fr-lc --out " + out.string() +
                       " --map " + (out / "map.ply").string() + " --voxel-size 0.1");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(contains(r.output, "loop closure: ")) << r.output;
  EXPECT_TRUE(contains(r.output, "map from the optimized poses")) << r.output;
  EXPECT_GT(std::filesystem::file_size(out / "map.ply"), 1000u);
  EXPECT_TRUE(contains(r.output, " keyframes, ")) << r.output;
  EXPECT_TRUE(contains(r.output, "ekf-fr-lc: 8 frames")) << r.output;
  for (const char* file :
       {"trajectory.txt", "trajectory_optimized.txt", "loops.jsonl", "graph.g2o", "summary.json"}) {
    EXPECT_TRUE(std::filesystem::exists(out / file)) << file;
  }
}

TEST(Cli, ReportOfTwoRunsIsOneHtmlFile) {
  test::ScratchDir dir("cli_report");
  const auto data = dir.path() / "wall";
  test::write_wall_dataset(data, 8);
  std::string run_dirs;
  for (const char* method : {"vro", "ekf-fr"}) {
    const auto out = dir.path() / method;
    const Result r = run("run " + data.string() + " --method " + method + " --out " + out.string());
    ASSERT_EQ(r.exit_code, 0) << r.output;
    run_dirs += " " + out.string();
  }
  const auto html_file = dir.path() / "report" / "report.html";
  const Result r = run("report" + run_dirs + " --out " + html_file.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(contains(r.output, "2 runs")) << r.output;
  std::ifstream in(html_file);
  const std::string html((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  for (const char* needle : {"<section id=\"summary\">", "<section id=\"trajectories\">",
                             ">ground truth</text>", ">ekf-fr</text>"}) {
    EXPECT_TRUE(contains(html, needle)) << needle;
  }

  EXPECT_EQ(run("report --help").exit_code, 0);
  const Result missing = run("report " + (dir.path() / "nope").string() + " --out x.html");
  EXPECT_NE(missing.exit_code, 0);
  EXPECT_TRUE(contains(missing.output, "nope")) << missing.output;
  const Result not_a_run =
      run("report " + data.string() + " --out " + (dir.path() / "x.html").string());
  EXPECT_EQ(not_a_run.exit_code, 1) << not_a_run.output;
  EXPECT_TRUE(contains(not_a_run.output, "summary.json")) << not_a_run.output;
}

TEST(Cli, RunWritesTheOverlayVideoItsFramesAndTheTerrainMap) {
  test::ScratchDir dir("cli_viz");
  const auto data = dir.path() / "wall";
  test::write_wall_dataset(data, 8);
  const auto out = dir.path() / "ekf-fr";
  const Result r =
      run("run " + data.string() + " --method ekf-fr --out " + out.string() + " --video " +
          (out / "overlay.mp4").string() + " --frames-png " + (out / "png").string() + " --map " +
          (out / "map.ply").string() + " --voxel-size 0.1");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(contains(r.output, "overlay: 8 frames")) << r.output;
  cv::VideoCapture video((out / "overlay.mp4").string());
  ASSERT_TRUE(video.isOpened());
  int frames = 0;
  cv::Mat image, first_png = cv::imread((out / "png" / "frame_000000.png").string());
  while (video.read(image)) {
    EXPECT_EQ(image.size(), first_png.size());
    ++frames;
  }
  EXPECT_EQ(frames, 8);
  for (int i = 0; i < 8; ++i) {
    EXPECT_TRUE(
        std::filesystem::exists(out / "png" / ("frame_00000" + std::to_string(i) + ".png")));
  }
  std::ifstream ply(out / "map.ply", std::ios::binary);
  std::string magic, format, comment, element, vertex;
  std::size_t vertices = 0;
  std::getline(ply, magic);
  std::getline(ply, format);
  std::getline(ply, comment);
  ply >> element >> vertex >> vertices;
  EXPECT_EQ(magic, "ply");
  EXPECT_EQ(format, "format binary_little_endian 1.0");
  EXPECT_GT(vertices, 50u);  // the wall, in 10 cm voxels
  EXPECT_TRUE(contains(r.output, std::to_string(vertices) + " points in 0.100 m voxels"))
      << r.output;
  EXPECT_FALSE(cv::imread((out / "map.png").string()).empty());
  std::ifstream summary(out / "summary.json");
  const std::string text((std::istreambuf_iterator<char>(summary)),
                         std::istreambuf_iterator<char>());
  EXPECT_TRUE(contains(text, "\"overlay\"")) << text;

  // vro has no map: its overlay draws the VRO inliers.
  const Result vro =
      run("run " + data.string() + " --method vro --out " + (dir.path() / "vro").string() +
          " --frames-png " + (dir.path() / "vro" / "png").string());
  ASSERT_EQ(vro.exit_code, 0) << vro.output;
  EXPECT_TRUE(std::filesystem::exists(dir.path() / "vro" / "png" / "frame_000007.png"));
  const Result gif = run("run " + data.string() + " --out " + (dir.path() / "o").string() +
                         " --video " + (dir.path() / "o.gif").string());
  EXPECT_EQ(gif.exit_code, 1) << gif.output;
  EXPECT_TRUE(contains(gif.output, ".mp4")) << gif.output;
}

TEST(Cli, PlotDrawsTrajectoriesInBothViewsAndNamesItsMistakes) {
  test::ScratchDir dir("cli_plot");
  const auto data = dir.path() / "wall";
  test::write_wall_dataset(data, 5);
  const auto vro_out = dir.path() / "vro";
  ASSERT_EQ(run("run " + data.string() + " --method vro --out " + vro_out.string()).exit_code, 0);
  const std::string gt = (data / "groundtruth.txt").string();
  const std::string est = (vro_out / "trajectory.txt").string();
  const auto plots = dir.path() / "plots";
  const Result r = run("plot --gt " + gt + " --est " + est + " --est " + gt + " --label vro" +
                       " --label copy --out " + plots.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* file : {"top_down.png", "side.png"}) {
    const cv::Mat image = cv::imread((plots / file).string());
    EXPECT_FALSE(image.empty()) << file;
  }
  // Over a terrain map, as the paper's Fig. 4-5.
  const auto map = dir.path() / "map.ply";
  ASSERT_EQ(run("run " + data.string() + " --method vro --out " + (dir.path() / "m").string() +
                " --map " + map.string())
                .exit_code,
            0);
  const Result over_map = run("plot --gt " + gt + " --est " + est + " --map " + map.string() +
                              " --out " + plots.string());
  ASSERT_EQ(over_map.exit_code, 0) << over_map.output;
  EXPECT_FALSE(cv::imread((plots / "map_top_down.png").string()).empty());
  const Result labels = run("plot --est " + est + " --label a --label b --out " + plots.string());
  EXPECT_EQ(labels.exit_code, 1) << labels.output;
  EXPECT_TRUE(contains(labels.output, "--label")) << labels.output;
  const Result missing = run("plot --est " + (dir.path() / "none.txt").string() + " --out x");
  EXPECT_NE(missing.exit_code, 0);
  EXPECT_TRUE(contains(missing.output, "none.txt")) << missing.output;
}

TEST(Cli, ConfigDumpReadsBackAndBadKeysAreNamed) {
  const Result dump = run("config --dump");
  ASSERT_EQ(dump.exit_code, 0) << dump.output;
  EXPECT_TRUE(contains(dump.output, "dataset:")) << dump.output;

  test::ScratchDir dir("cli_config");
  const auto path = dir.path() / "dumped.yaml";
  std::ofstream(path) << dump.output;
  const Result again = run("config --dump --config " + path.string());
  EXPECT_EQ(again.exit_code, 0) << again.output;
  EXPECT_EQ(again.output, dump.output);

  const auto bad = dir.path() / "bad.yaml";
  std::ofstream(bad) << "dataset:\n  scale: 3\n";
  const Result r = run("config --dump --config " + bad.string());
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_TRUE(contains(r.output, "dataset.scale")) << r.output;
}

}  // namespace
}  // namespace ekfslam
