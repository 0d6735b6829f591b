#include "ekfslam/viz/overlay_recorder.hpp"

#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include "ekfslam/core/error.hpp"
#include "support/test_data.hpp"
#include "viz_fixtures.hpp"

namespace ekfslam::viz {
namespace {

constexpr int kFrames = 7;

// Records kFrames steps of a camera moving along X; returns the overlay's size.
cv::Size record(OverlayRecorder& recorder) {
  const io::Frame frame = test::flat_frame(88, 72, 110.0, 100, 2.0f);
  for (int i = 0; i < kFrames; ++i) {
    pipeline::StepResult step;
    step.timestamp = 0.1 * i;
    step.T_world_cam.t = Vec3(0.05 * i, 0.0, 0.02 * i);
    step.vro_inlier_pixels = {Vec2(10 + i, 20)};
    recorder.on_frame(static_cast<std::size_t>(i), frame, step);
    recorder.on_step(static_cast<std::size_t>(i), step);
  }
  recorder.finish();
  RunTrack track;
  return render_overlay(0, {}, frame, track, OverlayConfig{}).size();
}

std::size_t frames_read_back(const std::filesystem::path& video, cv::Size& size) {
  cv::VideoCapture capture(video.string());
  EXPECT_TRUE(capture.isOpened()) << video;
  std::size_t n = 0;
  cv::Mat image;
  while (capture.read(image)) {
    size = image.size();
    ++n;
  }
  return n;
}

TEST(OverlayRecorder, AnMp4VideoHasOneFramePerStepAndReadsBackInBothCodecs) {
  ::ekfslam::test::ScratchDir dir("viz_video");
  for (const std::string codec : {"mp4v", "avc1"}) {  // both write on Debian 12's OpenCV
    const std::filesystem::path video = dir.path() / ("run_" + codec + ".mp4");
    OverlayRecorder recorder({video, {}, 10.0, codec}, OverlayConfig{});
    const cv::Size size = record(recorder);
    EXPECT_EQ(recorder.frames_written(), static_cast<std::size_t>(kFrames));
    EXPECT_EQ(recorder.codec(), codec);
    cv::Size read_size;
    EXPECT_EQ(frames_read_back(video, read_size), static_cast<std::size_t>(kFrames)) << codec;
    EXPECT_EQ(read_size, size);
    EXPECT_GT(recorder.ms_per_frame(), 0.0);
  }
}

TEST(OverlayRecorder, AnAviVideoAndPngFramesToo) {
  ::ekfslam::test::ScratchDir dir("viz_avi");
  const std::filesystem::path video = dir.path() / "run.avi";
  const std::filesystem::path pngs = dir.path() / "frames" / "deeper";
  OverlayRecorder recorder({video, pngs, 25.0}, OverlayConfig{});
  const cv::Size size = record(recorder);
  EXPECT_EQ(recorder.codec(), "MJPG");
  cv::Size read_size;
  EXPECT_EQ(frames_read_back(video, read_size), static_cast<std::size_t>(kFrames));
  for (int i = 0; i < kFrames; ++i) {
    const cv::Mat png = cv::imread((pngs / ("frame_00000" + std::to_string(i) + ".png")).string());
    ASSERT_FALSE(png.empty()) << i;
    EXPECT_EQ(png.size(), size);
  }
}

TEST(OverlayRecorder, AnUnknownVideoTypeOrBadFpsIsRejectedBeforeTheRun) {
  ::ekfslam::test::ScratchDir dir("viz_bad");
  EXPECT_THROW(OverlayRecorder({dir.path() / "run.gif", {}, 10.0}, OverlayConfig{}), InputError);
  EXPECT_THROW(OverlayRecorder({dir.path() / "run.mp4", {}, 0.0}, OverlayConfig{}), ConfigError);
  EXPECT_THROW(OverlayRecorder({{}, "/proc/no/such/dir", 10.0}, OverlayConfig{}), InputError);
  EXPECT_THROW(OverlayRecorder({dir.path() / "run.mp4", {}, 10.0, "xvid"}, OverlayConfig{}),
               ConfigError);
}

}  // namespace
}  // namespace ekfslam::viz
