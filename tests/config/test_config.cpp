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
      "  odometry_check_probability: 0.99\n",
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
  EXPECT_NE(error_of("ekf:\n  range_gate_probability: 1.5\n").find("ekf.range_gate_probability"),
            std::string::npos);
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
