#include "ekfslam/baseline/rgbd_input.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "ekfslam/core/error.hpp"
#include "ekfslam/core/random.hpp"
#include "ekfslam/sim/wall_scene.hpp"

namespace ekfslam::baseline {
namespace {

constexpr double kWallZ = 2.5;

io::Frame wall_frame(const camera::PinholeCamera& camera, std::uint64_t seed = 0) {
  core::RandomSource rng(seed);
  const sim::WallScene wall(rng, kWallZ);
  return wall.render(camera, core::Pose{}, 0.0, rng);
}

RgbdInputConverter converter_for(const camera::PinholeCamera& camera, double ratio = 0.0) {
  return RgbdInputConverter(camera, frontend::IntensityMapping{}, ratio);
}

TEST(RgbdInput, RadialRangeOfAToFWallBecomesItsConstantZDepth) {
  const camera::PinholeCamera camera(sim::sr4000_nominal_intrinsics());
  const io::Frame frame = wall_frame(camera);
  ASSERT_EQ(frame.range_type, camera::RangeType::radial);
  auto converter = converter_for(camera);
  const RgbdImages images = converter.convert(frame);
  ASSERT_EQ(images.depth.type(), CV_32FC1);
  ASSERT_EQ(images.grey.type(), CV_8UC1);
  EXPECT_EQ(cv::countNonZero(images.depth), camera.width() * camera.height());
  // The wall is fronto-parallel: every pixel's z is 2.5 m, while the radial range grows to
  // 2.5 / cos(27°) = 2.8 m at the corners. The simulated range noise is a few cm per pixel,
  // so compare 20×20 means: σ of a mean < 3 mm.
  const cv::Rect centre(78, 62, 20, 20), corner(0, 0, 20, 20);
  EXPECT_NEAR(cv::mean(images.depth(centre))[0], kWallZ, 0.01);
  EXPECT_NEAR(cv::mean(images.depth(corner))[0], kWallZ, 0.01);
  EXPECT_GT(cv::mean(frame.range(corner))[0], kWallZ + 0.2);  // what a missed conversion gives
}

TEST(RgbdInput, SensorPointsGiveTheirZ) {
  const camera::PinholeCamera camera(sim::sr4000_nominal_intrinsics());
  io::Frame frame = wall_frame(camera);
  frame.points = cv::Mat(frame.range.size(), CV_32FC3, cv::Vec3f(0.1f, -0.2f, 1.75f));
  frame.points.at<cv::Vec3f>(3, 4) = cv::Vec3f(0.0f, 0.0f, 0.0f);  // an invalid sensor point
  auto converter = converter_for(camera);
  const RgbdImages images = converter.convert(frame);
  EXPECT_FLOAT_EQ(images.depth.at<float>(10, 20), 1.75f);
  EXPECT_EQ(images.depth.at<float>(3, 4), 0.0f);
}

TEST(RgbdInput, LowConfidenceAndInvalidRangeAreZeroDepth) {
  const camera::PinholeCamera camera(sim::sr4000_nominal_intrinsics());
  io::Frame frame = wall_frame(camera);
  frame.confidence.setTo(cv::Scalar(4.0f));
  frame.confidence.at<float>(5, 6) = 1.0f;  // below 0.5 · 4
  frame.range.at<float>(7, 8) = std::numeric_limits<float>::quiet_NaN();
  auto converter = converter_for(camera, 0.5);
  const RgbdImages images = converter.convert(frame);
  EXPECT_EQ(images.depth.at<float>(5, 6), 0.0f);
  EXPECT_EQ(images.depth.at<float>(7, 8), 0.0f);
  EXPECT_GT(images.depth.at<float>(9, 10), 0.0f);
  EXPECT_EQ(cv::countNonZero(images.depth), camera.width() * camera.height() - 2);
}

TEST(RgbdInput, SixteenBitAmplitudeIsStretchedToEightBitGrey) {
  const camera::PinholeCamera camera(sim::sr4000_nominal_intrinsics());
  const io::Frame frame = wall_frame(camera);
  ASSERT_EQ(frame.intensity.type(), CV_16UC1);
  auto converter = converter_for(camera);
  const RgbdImages images = converter.convert(frame);
  double lo = 0.0, hi = 0.0;
  cv::minMaxLoc(images.grey, &lo, &hi);
  EXPECT_LT(lo, 10.0);  // the percentile stretch uses the whole 8-bit scale
  EXPECT_GT(hi, 245.0);
}

TEST(RgbdInput, DistortedImagesAreResampledOntoThePinholeGrid) {
  camera::CameraIntrinsics K = sim::sr4000_nominal_intrinsics();
  K.k1 = 0.3;  // pincushion: the ideal grid's corners lie outside the distorted image
  const camera::PinholeCamera camera(K);
  const io::Frame frame = wall_frame(camera);
  auto converter = converter_for(camera);
  const RgbdImages images = converter.convert(frame);
  // Still the wall's constant z wherever the ideal grid sees a measured pixel; nothing in
  // the corners.
  const cv::Rect centre(78, 62, 20, 20);
  EXPECT_NEAR(cv::mean(images.depth(centre))[0], kWallZ, 0.01);
  EXPECT_EQ(images.depth.at<float>(0, 0), 0.0f);
  EXPECT_EQ(images.grey.at<std::uint8_t>(0, 0), 0);
  // A pixel of the ideal grid shows what the distorted image shows where its ray landed.
  const Vec2 ideal(12.0, 10.0);
  const Vec2 normalized((ideal.x() - K.cx) / K.fx, (ideal.y() - K.cy) / K.fy);
  const Vec2 distorted = camera.distort(normalized);
  const double u = K.fx * distorted.x() + K.cx, v = K.fy * distorted.y() + K.cy;
  ASSERT_GT((Vec2(u, v) - ideal).norm(), 3.0);  // far enough to tell the two apart
  const cv::Mat source = frontend::to_detector_image(frame.intensity, {});
  cv::Mat sampled;
  cv::getRectSubPix(source, cv::Size(1, 1), cv::Point2f(u, v), sampled);
  EXPECT_NEAR(images.grey.at<std::uint8_t>(10, 12), sampled.at<std::uint8_t>(0, 0), 2);
  const Mat3 K_expected = (Mat3() << K.fx, 0, K.cx, 0, K.fy, K.cy, 0, 0, 1).finished();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) {
      EXPECT_EQ(converter.camera_matrix().at<double>(r, c), K_expected(r, c));
    }
  }
}

TEST(RgbdInput, AFrameOfAnotherSizeOrTypeIsAnInputError) {
  const camera::PinholeCamera camera(sim::sr4000_nominal_intrinsics());
  auto converter = converter_for(camera);
  camera::CameraIntrinsics small = sim::sr4000_nominal_intrinsics();
  small.width = 88;
  small.height = 72;
  const camera::PinholeCamera other(small);
  EXPECT_THROW(converter.convert(wall_frame(other)), InputError);
  io::Frame bad = wall_frame(camera);
  bad.range.convertTo(bad.range, CV_64FC1);
  EXPECT_THROW(converter.convert(bad), InputError);
}

}  // namespace
}  // namespace ekfslam::baseline
