#include "ekfslam/config/config.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "ekfslam/core/error.hpp"
#include "support/test_data.hpp"

namespace ekfslam::config {
namespace {

std::string error_of(const std::string& yaml) {
  try {
    parse_config(yaml, "test.yaml");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(Config, EmptyTextKeepsDefaults) {
  const Config c = parse_config("", "empty.yaml");
  EXPECT_FALSE(c.dataset.format.has_value());
  EXPECT_FALSE(c.dataset.depth_scale.has_value());
}

TEST(Config, ReadsEveryKey) {
  const Config c = parse_config("dataset:\n  format: tum\n  depth_scale: 1000\n", "t.yaml");
  ASSERT_TRUE(c.dataset.format.has_value());
  EXPECT_EQ(*c.dataset.format, io::DatasetFormat::tum);
  ASSERT_TRUE(c.dataset.depth_scale.has_value());
  EXPECT_DOUBLE_EQ(*c.dataset.depth_scale, 1000.0);
}

TEST(Config, DumpThenParseIsTheSameConfiguration) {
  Config c;
  c.dataset.format = io::DatasetFormat::sr4000;
  c.dataset.depth_scale = 5000.0;
  const std::string text = dump_config(c);
  const Config back = parse_config(text, "dump.yaml");
  EXPECT_EQ(back.dataset.format, c.dataset.format);
  EXPECT_EQ(back.dataset.depth_scale, c.dataset.depth_scale);
  EXPECT_EQ(dump_config(back), text);
  // and the defaults survive a round trip too
  EXPECT_EQ(dump_config(parse_config(dump_config(Config{}), "d.yaml")), dump_config(Config{}));
}

TEST(Config, UnknownKeysAreErrorsThatNameTheKey) {
  const std::string top = error_of("datset:\n  format: tum\n");
  EXPECT_NE(top.find("test.yaml"), std::string::npos) << top;
  EXPECT_NE(top.find("'datset'"), std::string::npos) << top;
  const std::string nested = error_of("dataset:\n  depthscale: 3\n");
  EXPECT_NE(nested.find("'dataset.depthscale'"), std::string::npos) << nested;
  EXPECT_NE(nested.find("depth_scale"), std::string::npos) << nested;  // lists the known keys
}

TEST(Config, BadValuesAreErrorsThatNameTheKey) {
  EXPECT_NE(error_of("dataset:\n  depth_scale: -1\n").find("'dataset.depth_scale' must be in"),
            std::string::npos);
  EXPECT_NE(error_of("dataset:\n  depth_scale: many\n").find("must be a number"),
            std::string::npos);
  EXPECT_NE(error_of("dataset:\n  format: kinect\n").find("'dataset.format' must be one of"),
            std::string::npos);
  EXPECT_NE(error_of("dataset: 3\n").find("must be a mapping"), std::string::npos);
  EXPECT_NE(error_of("- a\n- b\n").find("mapping of sections"), std::string::npos);
  EXPECT_NE(error_of("dataset: [unclosed\n").find("not valid YAML"), std::string::npos);
}

TEST(Config, ReadsTheFiltersOptionsBeyondThePaper) {
  EXPECT_FALSE(Config{}.method.ekf.observe_range);
  const Config c =
      parse_config("ekf:\n  observe_range: true\n  range_gate_probability: 0.95\n", "r.yaml");
  EXPECT_TRUE(c.method.ekf.observe_range);
  EXPECT_DOUBLE_EQ(c.method.ekf.range_gate_probability, 0.95);
  EXPECT_EQ(Config{}.method.ekf.min_icms_for_update, 3u);
  EXPECT_EQ(
      parse_config("ekf:\n  min_icms_for_update: 0\n", "m.yaml").method.ekf.min_icms_for_update,
      0u);
  EXPECT_NE(error_of("ekf:\n  observe_range: 3\n").find("ekf.observe_range"), std::string::npos);
  const Config robust = parse_config(
      "features:\n  min_keypoints: 120\n  adaptive_contrast_divisor: 3\nvro:\n  retry_ratio: 0.9\n"
      "  guided_retry: false\n  guided_radius_fraction: 0.05\n  guided_ratio: 0.7\n"
      "ekf:\n  min_liis_for_update: 6\n  odometry_check: false\n"
      "  odometry_check_probability: 0.99\n  reset_after_vro_failure: false\n",
      "r.yaml");
  EXPECT_EQ(robust.method.vro.features.min_keypoints, 120);
  EXPECT_DOUBLE_EQ(robust.method.vro.features.adaptive_contrast_divisor, 3.0);
  EXPECT_DOUBLE_EQ(robust.method.vro.retry_ratio, 0.9);
  EXPECT_TRUE(Config{}.method.vro.guided_retry);
  EXPECT_FALSE(robust.method.vro.guided_retry);
  EXPECT_DOUBLE_EQ(robust.method.vro.guided_radius_fraction, 0.05);
  EXPECT_DOUBLE_EQ(robust.method.vro.guided_ratio, 0.7);
  EXPECT_EQ(robust.method.ekf.min_liis_for_update, 6u);
  EXPECT_FALSE(robust.method.ekf.odometry_check);
  EXPECT_FALSE(robust.method.ekf.reset_after_vro_failure);
  EXPECT_DOUBLE_EQ(robust.method.ekf.odometry_check_probability, 0.99);
  EXPECT_NE(error_of("vro:\n  retry_ratio: 1.5\n").find("vro.retry_ratio"), std::string::npos);
  EXPECT_NE(error_of("vro:\n  guided_radius_fraction: 0\n").find("vro.guided_radius_fraction"),
            std::string::npos);
  EXPECT_NE(error_of("vro:\n  guided_retry: 2\n").find("vro.guided_retry"), std::string::npos);
  EXPECT_NE(error_of("features:\n  adaptive_contrast_divisor: 0.5\n")
                .find("features.adaptive_contrast_divisor"),
            std::string::npos);
  EXPECT_NE(
      error_of("ekf:\n  odometry_check_probability: 1\n").find("ekf.odometry_check_probability"),
      std::string::npos);
  EXPECT_EQ(parse_config("ekf:\n  shared_odometry: inflate\n", "s.yaml").method.ekf.shared_odometry,
            pipeline::SharedOdometry::inflate);
  EXPECT_NE(error_of("ekf:\n  shared_odometry: twice\n").find("ekf.shared_odometry"),
            std::string::npos);
  EXPECT_EQ(parse_config("ekf:\n  map_descriptor: latest\n", "d.yaml").method.ekf.map_descriptor,
            pipeline::MapDescriptor::latest);
  EXPECT_NE(error_of("ekf:\n  map_descriptor: newest\n").find("ekf.map_descriptor"),
            std::string::npos);
  EXPECT_EQ(parse_config("ekf:\n  landmark_drift_px: 0.2\n", "w.yaml").method.ekf.landmark_drift_px,
            0.2);
  EXPECT_NE(error_of("ekf:\n  landmark_drift_px: -1\n").find("ekf.landmark_drift_px"),
            std::string::npos);
  const pipeline::EkfSlamConfig drift =
      parse_config(
          "ekf:\n  estimate_landmark_drift: true\n  landmark_drift_window: 500\n"
          "  landmark_drift_min_residuals: 100\n  landmark_drift_min_tracks: 20\n"
          "  landmark_drift_max_px: 1.5\n  landmark_drift_remove_shared: true\n",
          "e.yaml")
          .method.ekf;
  EXPECT_TRUE(drift.keypoint_drift.enabled);
  EXPECT_TRUE(drift.keypoint_drift.remove_shared);
  EXPECT_EQ(drift.keypoint_drift.window, 500u);
  EXPECT_EQ(drift.keypoint_drift.min_residuals, 100u);
  EXPECT_EQ(drift.keypoint_drift.min_tracks, 20u);
  EXPECT_EQ(drift.keypoint_drift.max_sigma_px, 1.5);
  EXPECT_NE(
      error_of("ekf:\n  landmark_drift_min_tracks: 3\n").find("ekf.landmark_drift_min_tracks"),
      std::string::npos);
  EXPECT_NE(error_of("ekf:\n  range_gate_probability: 1.5\n").find("ekf.range_gate_probability"),
            std::string::npos);
}

TEST(Config, ReadsTheIteratedUpdateKeys) {
  EXPECT_EQ(Config{}.method.ekf.update.max_iterations, 1u);  // the paper's EKF update
  const Config c =
      parse_config("ekf:\n  update_iterations: 4\n  update_step_tolerance: 0.01\n", "i.yaml");
  EXPECT_EQ(c.method.ekf.update.max_iterations, 4u);
  EXPECT_DOUBLE_EQ(c.method.ekf.update.step_tolerance, 0.01);
  EXPECT_NE(dump_config(c).find("update_iterations: 4"), std::string::npos) << dump_config(c);
  for (const char* bad : {"0", "-2"}) {
    const std::string e = error_of(std::string("ekf:\n  update_iterations: ") + bad + "\n");
    EXPECT_NE(e.find("'ekf.update_iterations' must be in [1, 100], got " + std::string(bad)),
              std::string::npos)
        << e;
  }
  for (const char* bad : {"2.5", "three", "[1, 2]"}) {
    const std::string e = error_of(std::string("ekf:\n  update_iterations: ") + bad + "\n");
    EXPECT_NE(e.find("'ekf.update_iterations' must be an integer"), std::string::npos) << e;
  }
  EXPECT_NE(error_of("ekf:\n  update_step_tolerance: -1\n").find("'ekf.update_step_tolerance'"),
            std::string::npos);
}

TEST(Config, ReadsTheLoopClosureKeysIntoTheirOwnSections) {
  const Config c = parse_config(
      "loop:\n  min_matches: 25\n  max_candidates: 0\n  view_angle_rad: 1.2\n"
      "  keyframes:\n    translation_m: 0.25\n    max_keypoints: 80\n"
      "  matching:\n    ratio: 0.7\n  ransac:\n    min_inliers: 15\n"
      "  bootstrap:\n    resamples: 20\n  graph:\n    loop_loss: huber\n"
      "    max_iterations: 7\n",
      "l.yaml");
  const loop::LoopClosureConfig& l = c.method.loop;
  const loop::LoopClosureConfig defaults;
  EXPECT_EQ(l.min_matches, 25u);
  EXPECT_EQ(l.max_candidates, 0u);
  EXPECT_DOUBLE_EQ(l.view_angle_rad, 1.2);
  EXPECT_DOUBLE_EQ(l.keyframes.translation_m, 0.25);
  EXPECT_EQ(l.keyframes.max_keypoints, 80u);
  EXPECT_DOUBLE_EQ(l.keyframes.rotation_rad, defaults.keyframes.rotation_rad);
  EXPECT_DOUBLE_EQ(l.match.ratio, 0.7);
  EXPECT_EQ(l.ransac.min_inliers, 15u);
  EXPECT_EQ(l.bootstrap.resamples, 20u);
  EXPECT_EQ(l.graph.loop_loss, loop::RobustLoss::huber);
  EXPECT_EQ(l.graph.max_iterations, 7);
  // loop.ransac, loop.matching and loop.bootstrap are the loop closure's own, not VRO's.
  EXPECT_EQ(l.ransac.inlier_base_m, defaults.ransac.inlier_base_m);
  EXPECT_EQ(c.method.vro.ransac.min_inliers, frontend::RansacConfig{}.min_inliers);
  EXPECT_EQ(c.method.vro.matching.ratio, frontend::MatchConfig{}.ratio);
  EXPECT_EQ(c.method.vro.bootstrap.resamples, frontend::BootstrapConfig{}.resamples);
  // The dump names them and reads back the same.
  const std::string dump = dump_config(c);
  EXPECT_NE(dump.find("loop:"), std::string::npos) << dump;
  EXPECT_NE(dump.find("loop_loss: huber"), std::string::npos) << dump;
  EXPECT_EQ(dump_config(parse_config(dump, "d.yaml")), dump);
  EXPECT_EQ(config_to_json(c)["loop"]["keyframes"]["max_keypoints"], 80);
}

TEST(Config, BadLoopClosureKeysAreErrorsThatNameTheKey) {
  const std::string unknown = error_of("loop:\n  min_match: 3\n");
  EXPECT_NE(unknown.find("'loop.min_match' is not a configuration key"), std::string::npos)
      << unknown;
  EXPECT_NE(unknown.find("min_matches"), std::string::npos) << unknown;
  const std::string nested = error_of("loop:\n  graph:\n    loss_scale: 3\n");
  EXPECT_NE(nested.find("'loop.graph.loss_scale'"), std::string::npos) << nested;
  EXPECT_NE(error_of("loop:\n  ransac:\n    min_inliers: 2\n")
                .find("'loop.ransac.min_inliers' must be in [3, 1000000], got 2"),
            std::string::npos);
  EXPECT_NE(error_of("loop:\n  reach_probability: 1\n").find("'loop.reach_probability' must be in"),
            std::string::npos);
  EXPECT_NE(error_of("loop:\n  chain_covariance_scale: 0.5\n")
                .find("'loop.chain_covariance_scale' must be in"),
            std::string::npos);
  EXPECT_NE(error_of("loop:\n  keyframes:\n    translation_m: 0\n")
                .find("'loop.keyframes.translation_m' must be in"),
            std::string::npos);
  EXPECT_NE(error_of("loop:\n  graph:\n    loop_loss: tukey\n")
                .find("'loop.graph.loop_loss' must be one of: none, huber, cauchy (got 'tukey')"),
            std::string::npos);
  EXPECT_NE(error_of("loop:\n  keyframes: 3\n").find("'loop.keyframes' must be a mapping"),
            std::string::npos);
  EXPECT_NE(error_of("loop:\n  max_loops_per_keyframe: 0\n")
                .find("'loop.max_loops_per_keyframe' must be in"),
            std::string::npos);
  EXPECT_NE(error_of("loop:\n  solve_probability: 1\n").find("'loop.solve_probability' must be in"),
            std::string::npos);
  EXPECT_NE(error_of("loop:\n  release_revisits: 2\n").find("loop.release_revisits"),
            std::string::npos);
  EXPECT_NE(error_of("loop:\n  merge_revisits: maybe\n").find("loop.merge_revisits"),
            std::string::npos);
  const loop::LoopClosureConfig l =
      parse_config(
          "loop:\n  max_loops_per_keyframe: 4\n  solve_probability: 0\n  release_revisits: false\n"
          "  merge_revisits: false\n",
          "l.yaml")
          .method.loop;
  EXPECT_EQ(l.max_loops_per_keyframe, 4u);
  EXPECT_EQ(l.solve_probability, 0.0);
  EXPECT_FALSE(l.release_revisits);
  EXPECT_FALSE(l.merge_revisits);
  EXPECT_TRUE(loop::LoopClosureConfig{}.merge_revisits);
}

TEST(Config, LoadConfigReadsAFileAndNamesAMissingOne) {
  test::ScratchDir dir("config");
  const auto path = dir.path() / "c.yaml";
  std::ofstream(path) << "dataset:\n  depth_scale: 250\n";
  EXPECT_DOUBLE_EQ(*load_config(path).dataset.depth_scale, 250.0);
  EXPECT_THROW(load_config(dir.path() / "missing.yaml"), ConfigError);
}

}  // namespace
}  // namespace ekfslam::config
