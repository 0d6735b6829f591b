#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "ekfslam/core/error.hpp"
#include "ekfslam/io/dataset.hpp"
#include "ekfslam/io/tof_folder_writer.hpp"
#include "io_fixtures.hpp"
#include "support/test_data.hpp"

namespace ekfslam::io {
namespace {

namespace fs = std::filesystem;

camera::CameraIntrinsics small_camera() {
  camera::CameraIntrinsics k;
  k.width = 20;
  k.height = 15;
  k.fx = 25.0;
  k.fy = 26.0;
  k.cx = 9.5;
  k.cy = 7.0;
  k.k1 = -0.05;
  return k;
}

Frame make_frame(int index) {
  const camera::CameraIntrinsics k = small_camera();
  Frame frame{camera::PinholeCamera(k)};
  frame.timestamp = 10.0 + index / 30.0;
  frame.intensity.create(k.height, k.width, CV_16UC1);
  frame.range.create(k.height, k.width, CV_32FC1);
  frame.confidence.create(k.height, k.width, CV_32FC1);
  for (int v = 0; v < k.height; ++v) {
    for (int u = 0; u < k.width; ++u) {
      frame.intensity.at<std::uint16_t>(v, u) =
          static_cast<std::uint16_t>(1000 * index + 40 * v + u);
      frame.range.at<float>(v, u) = 0.5f + 0.1f * u + 0.01f * v + 0.3f * index;
      frame.confidence.at<float>(v, u) = 0.05f * ((u + v) % 20);
    }
  }
  frame.range.at<float>(0, 0) = 0.0f;
  frame.range.at<float>(0, 1) = std::numeric_limits<float>::quiet_NaN();
  return frame;
}

std::vector<Frame> make_frames(int count) {
  std::vector<Frame> frames;
  for (int i = 0; i < count; ++i) {
    frames.push_back(make_frame(i));
  }
  return frames;
}

Trajectory make_truth(int count) {
  Trajectory truth(count);
  for (int i = 0; i < count; ++i) {
    truth[i].timestamp = 10.0 + i / 30.0;
    truth[i].T_world_cam.t = Vec3(0.1 * i, 0.0, 1.0 / 3.0);
  }
  return truth;
}

TEST(TofFolder, WriteThenRead) {
  test::ScratchDir scratch("tof");
  const fs::path dir = scratch.path() / "seq";
  const std::vector<Frame> frames = make_frames(3);
  write_tof_folder(dir, small_camera(), camera::RangeType::radial, frames, make_truth(3));

  const auto dataset = open_dataset(dir);
  EXPECT_EQ(dataset->format(), DatasetFormat::tof_folder);
  ASSERT_EQ(dataset->size(), 3u);
  EXPECT_EQ(dataset->range_type(), camera::RangeType::radial);
  EXPECT_EQ(dataset->camera().intrinsics().fx, 25.0);
  EXPECT_EQ(dataset->camera().intrinsics().k1, -0.05);
  ASSERT_TRUE(dataset->ground_truth());
  EXPECT_EQ(dataset->ground_truth()->at(2).T_world_cam.t, make_truth(3)[2].T_world_cam.t);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(dataset->timestamp(i), frames[i].timestamp);  // lossless
    const Frame frame = dataset->frame(i);
    EXPECT_EQ(frame.range_type, camera::RangeType::radial);
    ASSERT_EQ(frame.intensity.type(), CV_16UC1);
    ASSERT_EQ(frame.range.type(), CV_32FC1);
    ASSERT_EQ(frame.confidence.type(), CV_32FC1);
    EXPECT_EQ(cv::norm(frame.intensity, frames[i].intensity, cv::NORM_INF), 0.0);
    EXPECT_NEAR(frame.range.at<float>(9, 13), frames[i].range.at<float>(9, 13), 0.5 / 5000 + 1e-6);
    EXPECT_NEAR(frame.confidence.at<float>(9, 13), frames[i].confidence.at<float>(9, 13),
                0.5 / 1000 + 1e-6);
    EXPECT_EQ(frame.range.at<float>(0, 0), 0.0f);
    EXPECT_EQ(frame.range.at<float>(0, 1), 0.0f);       // NaN written as invalid
    EXPECT_EQ(frame.confidence.at<float>(0, 1), 0.0f);  // 0 where the range is invalid
  }
}

TEST(TofFolder, IncrementalWriterEightBitIntensityAndNoConfidence) {
  test::ScratchDir scratch("tof_inc");
  const fs::path dir = scratch.path() / "seq";
  TofFolderOptions options;
  options.range_scale = 1000.0;
  TofFolderWriter writer(dir, small_camera(), camera::RangeType::z_depth, options);
  Frame frame = make_frame(0);
  frame.intensity = cv::Mat(15, 20, CV_8UC1, cv::Scalar(77));
  frame.confidence.release();
  writer.add(frame);
  EXPECT_EQ(writer.size(), 1u);
  const std::string list = test::read_text(dir / "frames.txt");
  EXPECT_NE(list.find("# range_scale 1000\n"), std::string::npos) << list;
  EXPECT_NE(list.find(" -\n"), std::string::npos) << list;

  const auto dataset = open_dataset(dir);
  EXPECT_EQ(dataset->range_type(), camera::RangeType::z_depth);
  const Frame back = dataset->frame(0);
  EXPECT_EQ(back.intensity.type(), CV_8UC1);
  EXPECT_EQ(back.intensity.at<std::uint8_t>(3, 3), 77);
  EXPECT_TRUE(back.confidence.empty());
  EXPECT_NEAR(back.range.at<float>(5, 5), frame.range.at<float>(5, 5), 0.5 / 1000 + 1e-6);
  EXPECT_FALSE(dataset->ground_truth());
}

TEST(TofFolder, WriterRejectsBadInput) {
  test::ScratchDir scratch("tof_writer_bad");
  const fs::path dir = scratch.path() / "seq";
  TofFolderWriter writer(dir, small_camera(), camera::RangeType::radial);
  Frame wrong_size = make_frame(0);
  wrong_size.range = cv::Mat(10, 10, CV_32FC1, cv::Scalar(1.0f));
  EXPECT_THROW(writer.add(wrong_size), InputError);
  Frame wrong_type = make_frame(0);
  wrong_type.range.convertTo(wrong_type.range, CV_64F);
  EXPECT_THROW(writer.add(wrong_type), InputError);
  Frame too_far = make_frame(0);
  too_far.range.at<float>(2, 2) = 20.0f;  // > 65534 / 5000 m
  EXPECT_THROW(writer.add(too_far), InputError);
  // An existing non-empty folder is refused.
  EXPECT_THROW(TofFolderWriter(dir, small_camera(), camera::RangeType::radial), InputError);
}

class TofFolderBadInput : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = scratch_.path() / "seq";
    write_tof_folder(dir_, small_camera(), camera::RangeType::radial, make_frames(2));
  }
  std::string open_error() const {
    try {
      open_dataset(dir_);
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  }
  std::string load_error(std::size_t index) const {
    try {
      open_dataset(dir_)->frame(index);
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  }
  test::ScratchDir scratch_{"tof_bad"};
  fs::path dir_;
};

TEST_F(TofFolderBadInput, MalformedListLine) {
  std::string list = test::read_text(dir_ / "frames.txt");
  list += "0.5 intensity/000000.png range/000000.png\n";
  test::write_text(dir_ / "frames.txt", list);
  const std::string message = open_error();
  EXPECT_NE(message.find("frames.txt:7"), std::string::npos) << message;
  EXPECT_NE(message.find("4 fields"), std::string::npos) << message;
}

TEST_F(TofFolderBadInput, BadHeaderScale) {
  test::write_text(dir_ / "frames.txt", "# range_scale zero\n");
  const std::string message = open_error();
  EXPECT_NE(message.find("frames.txt:1"), std::string::npos) << message;
  EXPECT_NE(message.find("range_scale"), std::string::npos) << message;
}

TEST_F(TofFolderBadInput, MissingCameraYaml) {
  fs::remove(dir_ / "camera.yaml");
  EXPECT_NE(open_error().find("camera.yaml"), std::string::npos);
}

TEST_F(TofFolderBadInput, UnknownCameraYamlKey) {
  test::write_text(dir_ / "camera.yaml", test::read_text(dir_ / "camera.yaml") + "focal: 3\n");
  const std::string message = open_error();
  EXPECT_NE(message.find("'focal'"), std::string::npos) << message;
  EXPECT_NE(message.find("camera.yaml"), std::string::npos) << message;
}

TEST_F(TofFolderBadInput, MissingWrongSizeAndWrongTypeImages) {
  fs::remove(dir_ / "range" / "000000.png");
  std::string message = load_error(0);
  EXPECT_NE(message.find("range/000000.png"), std::string::npos) << message;
  EXPECT_NE(message.find("frames.txt:5"), std::string::npos) << message;
  cv::imwrite((dir_ / "range" / "000000.png").string(), cv::Mat(15, 19, CV_16UC1, cv::Scalar(1)));
  EXPECT_NE(load_error(0).find("19x15, expected 20x15"), std::string::npos);
  cv::imwrite((dir_ / "confidence" / "000001.png").string(),
              cv::Mat(15, 20, CV_8UC3, cv::Scalar(1)));
  message = load_error(1);
  EXPECT_NE(message.find("confidence/000001.png"), std::string::npos) << message;
  EXPECT_NE(message.find("8UC3"), std::string::npos) << message;
}

}  // namespace
}  // namespace ekfslam::io
