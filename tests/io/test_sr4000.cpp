#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/core.hpp>

#include "ekfslam/core/error.hpp"
#include "ekfslam/io/camera_fit.hpp"
#include "ekfslam/io/dataset.hpp"
#include "ekfslam/io/sr4000_dat.hpp"
#include "ekfslam/io/sr4000_dataset.hpp"
#include "io_fixtures.hpp"
#include "support/test_data.hpp"

namespace ekfslam::io {
namespace {

namespace fs = std::filesystem;

/// One synthetic .dat text, generated once (it takes a few ms).
const std::string& dat_with_timestamp() {
  static const std::string text = test::sr4000_dat_text(0.0);
  return text;
}

std::string with_timestamp(double ms) {
  std::string text = dat_with_timestamp();
  const std::size_t at = text.find("% additional data / time stamp [ms]\n0\t");
  text.replace(at, std::string("% additional data / time stamp [ms]\n0").size(),
               "% additional data / time stamp [ms]\n" + std::to_string(static_cast<int>(ms)));
  return text;
}

void write_burst(const fs::path& dir) {
  const double stamps[] = {0, 31, 62, 93};
  for (int i = 0; i < 4; ++i) {
    test::write_text(dir / ("frm_000" + std::to_string(i + 1) + ".dat"), with_timestamp(stamps[i]));
  }
}

std::string dat_error(const std::string& text) {
  test::ScratchDir dir("dat_error");
  test::write_text(dir.path() / "frm_0001.dat", text);
  try {
    read_sr4000_dat(dir.path() / "frm_0001.dat");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Sr4000Dat, ParsesBlocksAndTimestamp) {
  test::ScratchDir dir("dat");
  test::write_text(dir.path() / "a.dat", with_timestamp(94));
  const Sr4000Frame dat = read_sr4000_dat(dir.path() / "a.dat");
  EXPECT_EQ(dat.z.size(), cv::Size(176, 144));
  EXPECT_NEAR(dat.z.at<float>(10, 20), test::sr4000_fixture_z(20, 10), 1e-4);
  EXPECT_EQ(dat.amplitude.at<float>(10, 20), 100 + 20 + 100);
  EXPECT_EQ(dat.confidence.at<float>(10, 20), (20 + 10) % 8);
  EXPECT_TRUE(std::isnan(dat.z.at<float>(3, 6)));
  EXPECT_EQ(dat.timestamp_ms, 94.0);
  EXPECT_EQ(read_sr4000_timestamp_ms(dir.path() / "a.dat"), 94.0);
  test::write_text(dir.path() / "b.dat", test::sr4000_dat_text(std::nullopt, 8, 4));
  EXPECT_FALSE(read_sr4000_timestamp_ms(dir.path() / "b.dat"));
  EXPECT_FALSE(read_sr4000_dat(dir.path() / "b.dat", 8, 4).timestamp_ms);
}

TEST(Sr4000Dat, MissingBlockIsNamed) {
  std::string text = dat_with_timestamp();
  const std::size_t begin = text.find("% Amplitude");
  text.erase(begin, text.find("% Confidence map") - begin);
  const std::string message = dat_error(text);
  EXPECT_NE(message.find("frm_0001.dat"), std::string::npos) << message;
  EXPECT_NE(message.find("'% Amplitude' is missing"), std::string::npos) << message;
}

TEST(Sr4000Dat, WrongValueCountIsNamed) {
  std::string text = dat_with_timestamp();
  const std::size_t row = text.find('\n', text.find("% Calibrated yVector")) + 1;
  const std::size_t row_end = text.find('\n', row);
  const std::size_t last_tab = text.rfind('\t', row_end);
  text.erase(last_tab, row_end - last_tab);  // drop the row's last value
  const std::string message = dat_error(text);
  EXPECT_NE(message.find("frm_0001.dat"), std::string::npos) << message;
  EXPECT_NE(message.find("'% Calibrated yVector'"), std::string::npos) << message;
  EXPECT_NE(message.find("175 values, expected 176"), std::string::npos) << message;
}

TEST(Sr4000Dat, WrongRowCountIsNamed) {
  std::string text = dat_with_timestamp();
  const std::size_t row = text.find('\n', text.find("% Confidence map")) + 1;
  text.erase(row, text.find('\n', row) + 1 - row);
  const std::string message = dat_error(text);
  EXPECT_NE(message.find("'% Confidence map'"), std::string::npos) << message;
  EXPECT_NE(message.find("143 rows, expected 144"), std::string::npos) << message;
}

TEST(Sr4000Dat, NonNumericValueIsNamed) {
  std::string text = dat_with_timestamp();
  const std::size_t row = text.find('\n', text.find("% Amplitude")) + 1;
  text.replace(row, text.find('\t', row) - row, "12x");
  const std::string message = dat_error(text);
  EXPECT_NE(message.find("'% Amplitude'"), std::string::npos) << message;
  EXPECT_NE(message.find("'12x' is not a number"), std::string::npos) << message;
}

TEST(Sr4000Dataset, ReadsBurstAndFitsCamera) {
  test::ScratchDir dir("sr4000");
  write_burst(dir.path());
  const auto dataset = open_dataset(dir.path());
  EXPECT_EQ(dataset->format(), DatasetFormat::sr4000);
  ASSERT_EQ(dataset->size(), 4u);
  EXPECT_DOUBLE_EQ(dataset->timestamp(0), 0.0);
  EXPECT_DOUBLE_EQ(dataset->timestamp(3), 0.093);
  EXPECT_EQ(dataset->range_type(), camera::RangeType::z_depth);
  EXPECT_FALSE(dataset->ground_truth());

  const camera::CameraIntrinsics truth = test::sr4000_fixture_intrinsics();
  const camera::CameraIntrinsics& fit = dataset->camera().intrinsics();
  EXPECT_EQ(fit.width, 176);
  EXPECT_EQ(fit.height, 144);
  EXPECT_NEAR(fit.fx, truth.fx, 0.2);
  EXPECT_NEAR(fit.fy, truth.fy, 0.2);
  EXPECT_NEAR(fit.cx, truth.cx, 0.2);
  EXPECT_NEAR(fit.cy, truth.cy, 0.2);
  EXPECT_NEAR(fit.k1, truth.k1, 0.02);
  EXPECT_NEAR(fit.p1, truth.p1, 1e-3);
  EXPECT_NEAR(fit.p2, truth.p2, 1e-3);
  EXPECT_NE(dataset->camera_source().find("fitted to sensor points of frm_0001.dat"),
            std::string::npos)
      << dataset->camera_source();

  const Frame frame = dataset->frame(2);
  EXPECT_DOUBLE_EQ(frame.timestamp, 0.062);
  EXPECT_EQ(frame.intensity.type(), CV_16UC1);
  EXPECT_EQ(frame.range.type(), CV_32FC1);
  EXPECT_EQ(frame.confidence.type(), CV_32FC1);
  EXPECT_EQ(frame.points.type(), CV_32FC3);
  EXPECT_EQ(frame.intensity.at<std::uint16_t>(10, 20), 220);
  EXPECT_EQ(frame.confidence.at<float>(10, 20), 6.0f);
  // The sensor's own point, and its pixel under the fitted model.
  const cv::Vec3f p = frame.points.at<cv::Vec3f>(100, 150);
  EXPECT_NEAR(p[2], test::sr4000_fixture_z(150, 100), 1e-4);
  EXPECT_EQ(frame.range.at<float>(100, 150), p[2]);
  const auto pixel = dataset->camera().project(Vec3(p[0], p[1], p[2]));
  ASSERT_TRUE(pixel);
  EXPECT_NEAR(pixel->x(), 150.0, 0.05);
  EXPECT_NEAR(pixel->y(), 100.0, 0.05);
  // Invalid pixels: z = 0 / amplitude 0, and z = nan.
  for (const int u : {5, 6}) {
    EXPECT_EQ(frame.range.at<float>(3, u), 0.0f);
    EXPECT_EQ(frame.confidence.at<float>(3, u), 0.0f);
    EXPECT_EQ(frame.points.at<cv::Vec3f>(3, u), cv::Vec3f(0, 0, 0));
  }
}

TEST(Sr4000Dataset, CameraYamlReplacesTheFitAndRadialRange) {
  test::ScratchDir dir("sr4000_yaml");
  test::write_text(dir.path() / "frm_0001.dat", dat_with_timestamp());
  test::write_text(dir.path() / "camera.yaml",
                   "fx: 220\nfy: 221\ncx: 88\ncy: 72\nrange_type: radial\n");
  const auto dataset = open_dataset(dir.path());
  EXPECT_EQ(dataset->camera().intrinsics().fx, 220.0);
  EXPECT_EQ(dataset->camera().width(), 176);
  EXPECT_NE(dataset->camera_source().find("camera.yaml"), std::string::npos);
  const Frame frame = dataset->frame(0);
  const cv::Vec3f p = frame.points.at<cv::Vec3f>(100, 150);
  EXPECT_FLOAT_EQ(frame.range.at<float>(100, 150), static_cast<float>(cv::norm(p)));
}

TEST(Sr4000Dataset, MissingTimestampsFallBackToIndexOver30) {
  test::ScratchDir dir("sr4000_nostamp");
  const std::string text = test::sr4000_dat_text(std::nullopt);
  test::write_text(dir.path() / "frm_0001.dat", text);
  test::write_text(dir.path() / "frm_0002.dat", text);
  const auto dataset = open_dataset(dir.path());
  EXPECT_DOUBLE_EQ(dataset->timestamp(1), kSr4000FallbackFramePeriod);
  EXPECT_NE(dataset->camera_source().find("timestamps: frame index / 30 s"), std::string::npos)
      << dataset->camera_source();
}

TEST(Sr4000Dataset, CorruptFrameNamesFileWhenLoaded) {
  test::ScratchDir dir("sr4000_corrupt");
  write_burst(dir.path());
  std::string text = with_timestamp(31);
  text.erase(text.find("% Calibrated xVector"), 3);  // the block header becomes data
  test::write_text(dir.path() / "frm_0002.dat", text);
  const auto dataset = open_dataset(dir.path());
  try {
    dataset->frame(1);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("frm_0002.dat"), std::string::npos) << e.what();
  }
}

TEST(CameraFit, PinholeOnlyWhenThereIsNoDistortion) {
  camera::CameraIntrinsics k;
  k.width = 40;
  k.height = 30;
  k.fx = 50;
  k.fy = 52;
  k.cx = 20;
  k.cy = 14;
  cv::Mat points(k.height, k.width, CV_32FC3);
  for (int v = 0; v < k.height; ++v) {
    for (int u = 0; u < k.width; ++u) {
      const double z = 2.0;
      points.at<cv::Vec3f>(v, u) = cv::Vec3f(static_cast<float>((u - k.cx) / k.fx * z),
                                             static_cast<float>((v - k.cy) / k.fy * z), z);
    }
  }
  const CameraFit fit = fit_camera_to_points(points, "mem");
  EXPECT_NEAR(fit.intrinsics.fx, 50.0, 1e-3);
  EXPECT_NEAR(fit.intrinsics.cy, 14.0, 1e-3);
  EXPECT_LT(fit.rms_px, 1e-3);
  EXPECT_EQ(fit.pixel_count, 1200u);
  EXPECT_THROW(fit_camera_to_points(cv::Mat(5, 5, CV_32FC3, cv::Scalar(0, 0, 0)), "mem"),
               InputError);
}

}  // namespace
}  // namespace ekfslam::io
