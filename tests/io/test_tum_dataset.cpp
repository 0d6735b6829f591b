#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "ekfslam/core/error.hpp"
#include "ekfslam/io/dataset.hpp"
#include "ekfslam/io/tum_dataset.hpp"
#include "ekfslam/io/tum_lists.hpp"
#include "io_fixtures.hpp"
#include "support/test_data.hpp"

namespace ekfslam::io {
namespace {

namespace fs = std::filesystem;

std::string load_error(const Dataset& dataset, std::size_t index) {
  try {
    dataset.frame(index);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

std::string open_error(const fs::path& path, const DatasetOptions& options = {}) {
  try {
    open_dataset(path, options);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(TumDataset, ReadsFramesDepthAndGroundTruth) {
  test::ScratchDir dir("tum");
  test::write_tum_fixture(dir.path(), 3, 16, 12);
  const auto dataset = open_dataset(dir.path());
  EXPECT_EQ(dataset->format(), DatasetFormat::tum);
  ASSERT_EQ(dataset->size(), 3u);
  EXPECT_EQ(dataset->camera().width(), 16);
  EXPECT_EQ(dataset->camera().intrinsics().fx, 20.0);
  EXPECT_EQ(dataset->range_type(), camera::RangeType::z_depth);
  EXPECT_NE(dataset->camera_source().find("camera.yaml"), std::string::npos);
  EXPECT_DOUBLE_EQ(dataset->timestamp(1), 0.1);  // the colour timestamp
  ASSERT_TRUE(dataset->ground_truth());
  EXPECT_EQ(dataset->ground_truth()->size(), 3u);
  EXPECT_EQ(dataset->ground_truth()->at(2).T_world_cam.t, Vec3(2, 0, 0));

  const Frame frame = dataset->frame(2);
  EXPECT_DOUBLE_EQ(frame.timestamp, 0.2);
  EXPECT_EQ(frame.intensity.type(), CV_8UC1);
  EXPECT_EQ(frame.range.type(), CV_32FC1);
  EXPECT_EQ(frame.intensity.size(), cv::Size(16, 12));
  EXPECT_EQ(frame.range.size(), cv::Size(16, 12));
  EXPECT_TRUE(frame.confidence.empty());
  EXPECT_TRUE(frame.points.empty());
  EXPECT_EQ(frame.camera.width(), 16);
  // Default TUM scale 5000 (camera.yaml has no depth_scale).
  EXPECT_FLOAT_EQ(frame.range.at<float>(7, 5), test::tum_fixture_raw_depth(2, 5, 7) / 5000.0f);
  EXPECT_EQ(frame.range.at<float>(0, 0), 0.0f);  // raw 0
  EXPECT_EQ(frame.range.at<float>(0, 1), 0.0f);  // raw 65535
  // Grey value of BGR (20, 100, 200).
  EXPECT_NEAR(frame.intensity.at<std::uint8_t>(3, 3), 0.114 * 20 + 0.587 * 100 + 0.299 * 200, 1.0);
  EXPECT_THROW(dataset->frame(3), std::out_of_range);
  EXPECT_THROW(dataset->timestamp(3), std::out_of_range);
}

TEST(TumDataset, DepthScaleFromYamlAndOptions) {
  test::ScratchDir dir("tum_scale");
  test::write_tum_fixture(dir.path(), 1, 8, 6, 1000.0);
  const float raw = static_cast<float>(test::tum_fixture_raw_depth(0, 4, 4));
  EXPECT_FLOAT_EQ(open_dataset(dir.path())->frame(0).range.at<float>(4, 4), raw / 1000.0f);
  DatasetOptions options;
  options.depth_scale = 2000.0;
  EXPECT_FLOAT_EQ(open_dataset(dir.path(), options)->frame(0).range.at<float>(4, 4), raw / 2000.0f);
  options.depth_scale = -1.0;
  EXPECT_THROW(open_dataset(dir.path(), options), ConfigError);
}

TEST(TumDataset, ImageSizeFromFirstFrameWhenCameraYamlHasNone) {
  test::ScratchDir dir("tum_size");
  test::write_tum_fixture(dir.path(), 2, 10, 7);
  test::write_text(dir.path() / "camera.yaml", "fx: 20\nfy: 20\ncx: 5\ncy: 3.5\n");
  const auto dataset = open_dataset(dir.path());
  EXPECT_EQ(dataset->camera().width(), 10);
  EXPECT_EQ(dataset->camera().height(), 7);
  EXPECT_EQ(dataset->frame(1).range.size(), cv::Size(10, 7));
}

TEST(TumDataset, SequentialCursor) {
  test::ScratchDir dir("tum_next");
  test::write_tum_fixture(dir.path(), 3, 8, 6);
  const auto dataset = open_dataset(dir.path());
  std::vector<double> timestamps;
  while (const auto frame = dataset->next()) {
    timestamps.push_back(frame->timestamp);
  }
  EXPECT_EQ(timestamps.size(), 3u);
  EXPECT_FALSE(dataset->next());
  dataset->seek(1);
  const auto frame = dataset->next();
  ASSERT_TRUE(frame);
  EXPECT_DOUBLE_EQ(frame->timestamp, 0.1);
}

TEST(TumLists, AssociatesNearestWithinWindow) {
  const std::vector<ListEntry> colour = {{0.0, "c0", ""}, {0.1, "c1", ""}, {0.2, "c2", ""}};
  const std::vector<ListEntry> depth = {
      {0.35, "d2", ""}, {0.005, "d0", ""}, {0.11, "d1", ""}, {0.115, "d1b", ""}};
  const auto pairs = associate_by_timestamp(colour, depth, 0.02);
  ASSERT_EQ(pairs.size(), 2u);
  EXPECT_EQ(pairs[0].colour.path, "c0");
  EXPECT_EQ(pairs[0].depth.path, "d0");
  EXPECT_EQ(pairs[1].colour.path, "c1");
  EXPECT_EQ(pairs[1].depth.path, "d1");
}

TEST(TumDataset, UsesAssociationsFileInEitherColumnOrder) {
  test::ScratchDir dir("tum_assoc");
  test::write_tum_fixture(dir.path(), 3, 8, 6);
  test::write_text(dir.path() / "associations.txt", "0.2 rgb/2.png 0.205 depth/0.png\n");
  auto dataset = open_dataset(dir.path());
  ASSERT_EQ(dataset->size(), 1u);
  EXPECT_DOUBLE_EQ(dataset->timestamp(0), 0.2);
  const float raw = static_cast<float>(test::tum_fixture_raw_depth(0, 4, 4));
  EXPECT_FLOAT_EQ(dataset->frame(0).range.at<float>(4, 4), raw / 5000.0f);
  test::write_text(dir.path() / "associations.txt", "0.005 depth/0.png 0.1 rgb/1.png\n");
  dataset = open_dataset(dir.path());
  ASSERT_EQ(dataset->size(), 1u);
  EXPECT_DOUBLE_EQ(dataset->timestamp(0), 0.1);
}

TEST(TumDataset, PublishedFreiburgIntrinsicsWithoutCameraYaml) {
  test::ScratchDir dir("tum_fr");
  const fs::path root = dir.path() / "rgbd_dataset_freiburg1_xyz";
  test::write_tum_fixture(root, 1, 8, 6);
  fs::remove(root / "camera.yaml");
  const auto dataset = open_dataset(root);
  EXPECT_EQ(dataset->camera().intrinsics().fx, 517.3);
  EXPECT_EQ(dataset->camera().intrinsics().k3, 1.1633);
  EXPECT_EQ(dataset->camera().width(), 640);
  EXPECT_NE(dataset->camera_source().find("freiburg1"), std::string::npos);
  EXPECT_EQ(tum_published_intrinsics("rgbd_dataset_freiburg2_desk")->intrinsics.fy, 521.0);
  EXPECT_EQ(tum_published_intrinsics("rgbd_dataset_freiburg3_office")->intrinsics.k1, 0.0);
  EXPECT_FALSE(tum_published_intrinsics("my_kinect"));
}

TEST(TumDataset, NoCameraModelSaysWhichFileToAdd) {
  test::ScratchDir dir("tum_nocam");
  test::write_tum_fixture(dir.path(), 1, 8, 6);
  fs::remove(dir.path() / "camera.yaml");
  const std::string message = open_error(dir.path());
  EXPECT_NE(message.find((dir.path() / "camera.yaml").string()), std::string::npos) << message;
  EXPECT_NE(message.find("fx"), std::string::npos) << message;
}

TEST(TumDataset, MissingCorruptWrongSizeOrTypeImagesNameTheFile) {
  test::ScratchDir dir("tum_bad_images");
  test::write_tum_fixture(dir.path(), 4, 8, 6);
  fs::remove(dir.path() / "rgb" / "0.png");
  test::write_text(dir.path() / "depth" / "1.png", "this is not a png");
  cv::imwrite((dir.path() / "rgb" / "2.png").string(), cv::Mat(5, 8, CV_8UC3, cv::Scalar(1)));
  cv::imwrite((dir.path() / "depth" / "3.png").string(), cv::Mat(6, 8, CV_8UC1, cv::Scalar(1)));
  const auto dataset = open_dataset(dir.path());
  ASSERT_EQ(dataset->size(), 4u);
  const std::pair<const char*, const char*> cases[] = {{"rgb/0.png", "does not exist"},
                                                       {"depth/1.png", "cannot be decoded"},
                                                       {"rgb/2.png", "8x5, expected 8x6"},
                                                       {"depth/3.png", "8UC1"}};
  for (std::size_t i = 0; i < 4; ++i) {
    const std::string message = load_error(*dataset, i);
    EXPECT_NE(message.find(cases[i].first), std::string::npos) << message;
    EXPECT_NE(message.find(cases[i].second), std::string::npos) << message;
  }
}

TEST(TumDataset, MalformedListLineNamesFileAndLine) {
  test::ScratchDir dir("tum_bad_list");
  test::write_tum_fixture(dir.path(), 2, 8, 6);
  test::write_text(dir.path() / "rgb.txt", "# c\n0 rgb/0.png\n0.1 rgb/1.png extra\n");
  std::string message = open_error(dir.path());
  EXPECT_NE(message.find("rgb.txt:3"), std::string::npos) << message;
  test::write_text(dir.path() / "rgb.txt", "zero rgb/0.png\n");
  message = open_error(dir.path());
  EXPECT_NE(message.find("rgb.txt:1"), std::string::npos) << message;
  EXPECT_NE(message.find("timestamp"), std::string::npos) << message;
}

TEST(TumDataset, MissingListFileWhenFormatForced) {
  test::ScratchDir dir("tum_forced");
  test::write_text(dir.path() / "rgb.txt", "0 rgb/0.png\n");
  DatasetOptions options;
  options.format = DatasetFormat::tum;
  const std::string message = open_error(dir.path(), options);
  EXPECT_NE(message.find("depth.txt"), std::string::npos) << message;
}

TEST(TumDataset, NoPairsIsAnError) {
  test::ScratchDir dir("tum_nopairs");
  test::write_tum_fixture(dir.path(), 2, 8, 6);
  test::write_text(dir.path() / "depth.txt", "5.0 depth/0.png\n");
  EXPECT_NE(open_error(dir.path()).find("no frames"), std::string::npos);
}

}  // namespace
}  // namespace ekfslam::io
