// ekfslam::Slam::process() on the caller's buffers: every pixel format it documents, row
// strides, and a typed error for each kind of bad input, after which it still works.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "ekfslam/core/error.hpp"
#include "slam_fixtures.hpp"

namespace ekfslam {
namespace {

// The error message of `f`, which must throw InputError.
template <class F>
std::string input_error(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no InputError";
  return "";
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

TEST(SlamInputs, SixteenBitRangeIsScaledToMetres) {
  const std::vector<io::Frame> frames = test::box_room_frames(3);
  Camera camera = test::box_room_camera();
  camera.range_units_per_metre = 5000.0;  // TUM RGB-D
  Slam raw(SlamConfig{}, camera);
  Slam metres(SlamConfig{}, camera);
  for (const io::Frame& frame : frames) {
    cv::Mat raw16;
    frame.range.convertTo(raw16, CV_16UC1, 5000.0);
    cv::Mat quantized;
    raw16.convertTo(quantized, CV_32FC1, 1.0 / 5000.0);
    const Result a =
        raw.process(frame.timestamp, test::view_of(frame.intensity), test::view_of(raw16));
    const Result b =
        metres.process(frame.timestamp, test::view_of(frame.intensity), test::view_of(quantized));
    // The same ranges up to float rounding (1/5000 in float against ÷ 5000 in double).
    EXPECT_LT((a.T_world_cam.matrix() - b.T_world_cam.matrix()).norm(), 1e-5);
    EXPECT_EQ(a.inliers, b.inliers);
  }
}

TEST(SlamInputs, StridedSixteenBitIntensityAndConfidenceAreRead) {
  const std::vector<io::Frame> frames = test::box_room_frames(3);
  Slam plain(SlamConfig{}, test::box_room_camera());
  Slam strided(SlamConfig{}, test::box_room_camera());
  for (const io::Frame& frame : frames) {
    // The same pixels inside wider buffers (16 bytes of padding per row).
    cv::Mat wide_intensity(frame.intensity.rows, frame.intensity.cols + 8, CV_16UC1,
                           cv::Scalar(999));
    cv::Mat intensity16 = wide_intensity.colRange(0, frame.intensity.cols);
    frame.intensity.convertTo(intensity16, CV_16UC1, 256.0);
    cv::Mat wide_range(frame.range.rows, frame.range.cols + 4, CV_32FC1, cv::Scalar(-1.0));
    cv::Mat range = wide_range.colRange(0, frame.range.cols);
    frame.range.copyTo(range);
    const cv::Mat confidence(frame.range.size(), CV_8UC1, cv::Scalar(200));
    ASSERT_FALSE(range.isContinuous());
    const Result a = plain.process(frame.timestamp, test::view_of(frame.intensity.clone()),
                                   test::view_of(frame.range.clone()));
    const Result b = strided.process(frame.timestamp, test::view_of(intensity16),
                                     test::view_of(range), test::view_of(confidence));
    EXPECT_FALSE(b.odometry_failed) << b.odometry_status;
    EXPECT_LT((a.T_world_cam.translation() - b.T_world_cam.translation()).norm(), 0.005);
  }
}

TEST(SlamInputs, BadInputThrowsATypedErrorNamingIt) {
  const std::vector<io::Frame> frames = test::box_room_frames(2);
  const ImageView intensity = test::view_of(frames[0].intensity);
  const ImageView range = test::view_of(frames[0].range);
  Slam slam(SlamConfig{}, test::box_room_camera());

  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(
      contains(input_error([&] { (void)slam.process(nan, intensity, range); }), "not finite"));
  ImageView small = intensity;
  small.width -= 1;
  EXPECT_TRUE(contains(input_error([&] { (void)slam.process(0.0, small, range); }), "320x240"));
  EXPECT_TRUE(contains(input_error([&] { (void)slam.process(0.0, intensity, ImageView{}); }),
                       "range image: no data"));
  EXPECT_TRUE(contains(input_error([&] { (void)slam.process(0.0, range, range); }),
                       "intensity image: pixel format f32"));
  EXPECT_TRUE(contains(input_error([&] { (void)slam.process(0.0, intensity, intensity); }),
                       "range image: pixel format u8"));
  ImageView short_rows = range;
  short_rows.stride_bytes = 4;
  EXPECT_TRUE(
      contains(input_error([&] { (void)slam.process(0.0, intensity, short_rows); }), "stride"));

  // None of them reached the estimator: the first frame still starts the run.
  const Result first = slam.process(1.0, intensity, range);
  EXPECT_EQ(first.odometry_status, "first_frame");
  EXPECT_TRUE(contains(input_error([&] { (void)slam.process(1.0, intensity, range); }),
                       "not after the previous"));
  const Result second =
      slam.process(1.1, test::view_of(frames[1].intensity), test::view_of(frames[1].range));
  EXPECT_FALSE(second.odometry_failed);
}

TEST(SlamInputs, BadConfigurationThrowsConfigError) {
  Camera camera = test::box_room_camera();
  camera.range_units_per_metre = 0.0;
  EXPECT_THROW(Slam(SlamConfig{}, camera), ConfigError);
  SlamConfig config;
  config.config.method.ekf.map.min_observed_ratio = -1.0;
  EXPECT_THROW(Slam(config, test::box_room_camera()), ConfigError);
  Camera no_focal = test::box_room_camera();
  no_focal.intrinsics.fx = 0.0;
  EXPECT_THROW(Slam(SlamConfig{}, no_focal), InputError);
}

}  // namespace
}  // namespace ekfslam
