// The shared recorded sequences (../shared/data), read in place; skipped when absent.

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "ekfslam/io/camera_fit.hpp"
#include "ekfslam/io/dataset.hpp"
#include "ekfslam/io/text_fields.hpp"
#include "support/test_data.hpp"

namespace ekfslam::io {
namespace {

TEST(RealData, SevenScenes) {
  EKFSLAM_REQUIRE_SHARED_DATA(root, "7scenes_1000");
  const auto dataset = open_dataset(root);
  EXPECT_EQ(dataset->format(), DatasetFormat::tum);
  ASSERT_EQ(dataset->size(), 1000u);
  EXPECT_EQ(dataset->camera().width(), 640);
  EXPECT_EQ(dataset->camera().height(), 480);
  EXPECT_EQ(dataset->camera().intrinsics().fx, 585.0);
  EXPECT_FALSE(dataset->camera().has_distortion());
  for (const std::size_t i : {0u, 1u, 500u, 999u}) {
    EXPECT_NEAR(dataset->timestamp(i), i / 30.0, 1e-6) << i;
  }
  ASSERT_TRUE(dataset->ground_truth());
  EXPECT_EQ(dataset->ground_truth()->size(), 1000u);

  const Frame frame = dataset->frame(500);
  EXPECT_EQ(frame.intensity.type(), CV_8UC1);
  EXPECT_EQ(frame.intensity.size(), cv::Size(640, 480));
  EXPECT_EQ(frame.range.size(), cv::Size(640, 480));
  const cv::Mat raw = cv::imread((root / "depth" / "16.666667.png").string(), cv::IMREAD_UNCHANGED);
  ASSERT_EQ(raw.type(), CV_16UC1);
  int checked = 0;
  for (const cv::Point pixel : {cv::Point(320, 240), cv::Point(100, 50), cv::Point(600, 400)}) {
    const std::uint16_t value = raw.at<std::uint16_t>(pixel);
    const float expected = (value == 0 || value == 65535) ? 0.0f : value / 1000.0f;
    EXPECT_FLOAT_EQ(frame.range.at<float>(pixel), expected) << pixel;
    checked += value > 0 && value < 65535;
  }
  EXPECT_GT(checked, 0);
}

/// Value of block row `row`, column `col` read straight from a .dat file (first block
/// line = `first_line`, 1-based).
double dat_value(const std::filesystem::path& file, int first_line, int row, int col) {
  std::ifstream in(file);
  std::string line;
  for (int i = 0; i < first_line + row; ++i) {
    std::getline(in, line);
  }
  return *parse_double(split_fields(line).at(col));
}

TEST(RealData, Sr4000BurstY1) {
  EKFSLAM_REQUIRE_SHARED_DATA(root, "sr4000_samples/Y1");
  const auto dataset = open_dataset(root);
  EXPECT_EQ(dataset->format(), DatasetFormat::sr4000);
  ASSERT_EQ(dataset->size(), 4u);
  EXPECT_EQ(dataset->camera().width(), 176);
  EXPECT_EQ(dataset->camera().height(), 144);
  std::cout << "[ info     ] " << dataset->camera_source() << "\n";
  EXPECT_NE(dataset->camera_source().find("frm_0001.dat"), std::string::npos);
  EXPECT_DOUBLE_EQ(dataset->timestamp(0), 0.0);
  EXPECT_DOUBLE_EQ(dataset->timestamp(1), 0.032);
  EXPECT_DOUBLE_EQ(dataset->timestamp(3), 0.094);

  const Frame frame = dataset->frame(0);
  EXPECT_EQ(frame.intensity.type(), CV_16UC1);
  EXPECT_EQ(frame.points.size(), cv::Size(176, 144));
  // Distance block from line 2, xVector from 147, yVector from 292, amplitude from 437.
  const auto file = root / "frm_0001.dat";
  int valid = 0;
  for (const cv::Point pixel : {cv::Point(0, 0), cv::Point(88, 72), cv::Point(175, 143)}) {
    const double z = dat_value(file, 2, pixel.y, pixel.x);
    const double x = dat_value(file, 147, pixel.y, pixel.x);
    const double y = dat_value(file, 292, pixel.y, pixel.x);
    const double amplitude = dat_value(file, 437, pixel.y, pixel.x);
    EXPECT_EQ(frame.intensity.at<std::uint16_t>(pixel), amplitude) << pixel;
    if (z > 0 && amplitude > 0) {
      const cv::Vec3f p = frame.points.at<cv::Vec3f>(pixel);
      EXPECT_FLOAT_EQ(p[0], static_cast<float>(-x)) << pixel;
      EXPECT_FLOAT_EQ(p[1], static_cast<float>(-y)) << pixel;
      EXPECT_FLOAT_EQ(p[2], static_cast<float>(z)) << pixel;
      EXPECT_FLOAT_EQ(frame.range.at<float>(pixel), static_cast<float>(z)) << pixel;
      ++valid;
    }
  }
  EXPECT_GT(valid, 0);

  // The linear pinhole fit (the first stage) matches the data's README: fx ≈ 222.9,
  // fy ≈ 225.8, cx ≈ 87.5, cy ≈ 71.5, ~2.5 px rms.
  const CameraFit fit = fit_camera_to_points(frame.points, file.string());
  EXPECT_NEAR(fit.pinhole.fx, 222.9, 3.0);
  EXPECT_NEAR(fit.pinhole.fy, 225.8, 3.0);
  EXPECT_NEAR(fit.pinhole.cx, 87.5, 2.0);
  EXPECT_NEAR(fit.pinhole.cy, 71.5, 2.0);
  EXPECT_NEAR(fit.pinhole_rms_px, 2.5, 0.5);
  // With distortion the residual drops well below a pixel, and the focal length becomes
  // the paraxial one: the SR4000's 10 mm lens over 40 µm pixels, 250 px, square pixels.
  const camera::CameraIntrinsics& k = dataset->camera().intrinsics();
  EXPECT_TRUE(fit.distortion);
  EXPECT_EQ(k.fx, fit.intrinsics.fx);
  EXPECT_LT(fit.rms_px, 0.3);
  EXPECT_NEAR(camera_rms_residual(dataset->camera(), frame.points), fit.rms_px, 1e-6);
  EXPECT_NEAR(k.fx, 250.0, 5.0);
  EXPECT_NEAR(k.fy, k.fx, 1.0);
  EXPECT_NEAR(k.cx, 87.5, 1.0);
  EXPECT_NEAR(k.cy, 71.5, 1.0);
  EXPECT_LT(k.k1, -0.5);  // strong barrel distortion
  // Undistortion converges over the whole image, corners included.
  for (const cv::Point corner : {cv::Point(0, 0), cv::Point(175, 0), cv::Point(0, 143),
                                 cv::Point(175, 143), cv::Point(88, 0), cv::Point(0, 72)}) {
    const cv::Vec3f q = frame.points.at<cv::Vec3f>(corner);
    if (q[2] > 0.0f) {
      const auto normalized = dataset->camera().pixel_to_normalized(Vec2(corner.x, corner.y));
      ASSERT_TRUE(normalized) << corner;
      EXPECT_NEAR(normalized->x(), q[0] / q[2], 1.0 / k.fx) << corner;
      EXPECT_NEAR(normalized->y(), q[1] / q[2], 1.0 / k.fy) << corner;
    }
  }
  // The fitted model puts the sensor's points near their pixels.
  const cv::Vec3f p = frame.points.at<cv::Vec3f>(72, 88);
  const auto pixel = dataset->camera().project(Vec3(p[0], p[1], p[2]));
  ASSERT_TRUE(pixel);
  EXPECT_NEAR(pixel->x(), 88.0, 0.5);
  EXPECT_NEAR(pixel->y(), 72.0, 0.5);
}

}  // namespace
}  // namespace ekfslam::io
