#include <gtest/gtest.h>

#include "ekfslam/core/error.hpp"
#include "ekfslam/io/camera_yaml.hpp"
#include "io_fixtures.hpp"
#include "support/test_data.hpp"

namespace ekfslam::io {
namespace {

std::string error_of(const std::filesystem::path& path) {
  try {
    read_camera_yaml(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(CameraYaml, ReadsEveryKey) {
  test::ScratchDir dir("yaml");
  const auto path = dir.path() / "camera.yaml";
  test::write_text(path,
                   "# comment\nwidth: 640\nheight: 480\nfx: 585.5\nfy: 586\ncx: 320\ncy: 240\n"
                   "k1: 0.1\nk2: -0.2\np1: 0.001\np2: -0.002\nk3: 0.3\n"
                   "depth_scale: 1000.0  # mm\nrange_type: radial\n");
  const CameraYaml yaml = read_camera_yaml(path);
  EXPECT_TRUE(yaml.has_intrinsics());
  EXPECT_EQ(yaml.width, 640);
  EXPECT_EQ(yaml.height, 480);
  EXPECT_EQ(yaml.depth_scale, 1000.0);
  EXPECT_EQ(yaml.range_type, camera::RangeType::radial);
  const camera::CameraIntrinsics k = intrinsics_from_yaml(yaml, 1, 1);
  EXPECT_EQ(k.width, 640);
  EXPECT_EQ(k.fx, 585.5);
  EXPECT_EQ(k.fy, 586.0);
  EXPECT_EQ(k.k1, 0.1);
  EXPECT_EQ(k.k2, -0.2);
  EXPECT_EQ(k.p1, 0.001);
  EXPECT_EQ(k.p2, -0.002);
  EXPECT_EQ(k.k3, 0.3);
}

TEST(CameraYaml, WriteThenRead) {
  test::ScratchDir dir("yaml_write");
  camera::CameraIntrinsics k;
  k.width = 176;
  k.height = 144;
  k.fx = 222.9123456789;
  k.fy = 225.8;
  k.cx = 87.5;
  k.cy = 71.5;
  k.k1 = -0.123456789012345;
  write_camera_yaml(dir.path() / "camera.yaml", k, camera::RangeType::z_depth, 5000.0);
  const CameraYaml yaml = read_camera_yaml(dir.path() / "camera.yaml");
  const camera::CameraIntrinsics back = intrinsics_from_yaml(yaml, 0, 0);
  EXPECT_EQ(back.width, 176);
  EXPECT_EQ(back.fx, k.fx);
  EXPECT_EQ(back.k1, k.k1);
  EXPECT_EQ(yaml.depth_scale, 5000.0);
  EXPECT_EQ(yaml.range_type, camera::RangeType::z_depth);
}

TEST(CameraYaml, MissingSizeTakesDefaults) {
  test::ScratchDir dir("yaml_defaults");
  test::write_text(dir.path() / "camera.yaml", "fx: 1\nfy: 2\ncx: 3\ncy: 4\n");
  const auto k = intrinsics_from_yaml(read_camera_yaml(dir.path() / "camera.yaml"), 64, 48);
  EXPECT_EQ(k.width, 64);
  EXPECT_EQ(k.height, 48);
  EXPECT_EQ(k.k1, 0.0);
}

TEST(CameraYaml, RejectsUnknownKeyNamingKeyAndFile) {
  test::ScratchDir dir("yaml_unknown");
  const auto path = dir.path() / "camera.yaml";
  test::write_text(path, "fx: 1\nfz: 2\n");
  const std::string message = error_of(path);
  EXPECT_NE(message.find("'fz'"), std::string::npos) << message;
  EXPECT_NE(message.find(path.string()), std::string::npos) << message;
  EXPECT_NE(message.find("unknown key"), std::string::npos) << message;
}

TEST(CameraYaml, RejectsBadValuesNamingKey) {
  test::ScratchDir dir("yaml_bad");
  const auto path = dir.path() / "camera.yaml";
  const std::pair<const char*, const char*> cases[] = {{"fx: abc\n", "'fx'"},
                                                       {"fx: -5\n", "'fx'"},
                                                       {"width: 10.5\n", "'width'"},
                                                       {"height: 0\n", "'height'"},
                                                       {"k1: [1, 2]\n", "'k1'"},
                                                       {"depth_scale: 0\n", "'depth_scale'"},
                                                       {"range_type: sideways\n", "'range_type'"},
                                                       {"cy: .nan\n", "'cy'"}};
  for (const auto& [text, key] : cases) {
    test::write_text(path, text);
    const std::string message = error_of(path);
    EXPECT_NE(message.find(key), std::string::npos) << text << " -> " << message;
    EXPECT_NE(message.find(path.string()), std::string::npos) << message;
  }
}

TEST(CameraYaml, RejectsMalformedYamlAndNonMaps) {
  test::ScratchDir dir("yaml_malformed");
  const auto path = dir.path() / "camera.yaml";
  test::write_text(path, "fx: [1, 2\n");
  EXPECT_NE(error_of(path).find(path.string()), std::string::npos);
  test::write_text(path, "- 1\n- 2\n");
  EXPECT_NE(error_of(path).find("map"), std::string::npos);
}

TEST(CameraYaml, MissingFocalLengthIsNamed) {
  test::ScratchDir dir("yaml_missing");
  const auto path = dir.path() / "camera.yaml";
  test::write_text(path, "fx: 1\nfy: 1\ncx: 2\n");
  try {
    intrinsics_from_yaml(read_camera_yaml(path), 10, 10);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("'cy'"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace ekfslam::io
