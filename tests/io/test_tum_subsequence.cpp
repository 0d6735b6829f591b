// Derived TUM sequences (io/tum_subsequence.hpp) of a small TUM folder the test writes: the
// right frames, their ground truth and camera, and degraded colour images.

#include "ekfslam/io/tum_subsequence.hpp"

#include <gtest/gtest.h>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "ekfslam/core/error.hpp"
#include "ekfslam/io/dataset.hpp"
#include "io_fixtures.hpp"
#include "support/test_data.hpp"

namespace ekfslam::io {
namespace {

namespace fs = std::filesystem;

// A 7-frame TUM folder (colour at 0.1·i s, ground truth x = i m) whose colour images are a
// checkerboard of 2 px squares, brighter with i: textured, so contrast and blur show.
void write_source(const fs::path& dir) {
  test::write_tum_fixture(dir, 7, 16, 12);
  for (int i = 0; i < 7; ++i) {
    cv::Mat colour(12, 16, CV_8UC3);
    for (int v = 0; v < 12; ++v) {
      for (int u = 0; u < 16; ++u) {
        const int value = ((u / 2 + v / 2) % 2 == 0 ? 40 : 200) + i;
        colour.at<cv::Vec3b>(v, u) = cv::Vec3b(value, value, value);
      }
    }
    cv::imwrite((dir / "rgb" / (std::to_string(i) + ".png")).string(), colour);
  }
}

double grey_std(const cv::Mat& image) {
  cv::Scalar mean, std;
  cv::meanStdDev(image, mean, std);
  return std[0];
}

TEST(TumSubsequence, KeepsEveryNthFrameWithItsGroundTruthAndCamera) {
  test::ScratchDir dir("tum_subsequence");
  write_source(dir.path() / "source");
  TumSubsequenceOptions options;
  options.step = 3;
  const TumSubsequence written =
      write_tum_subsequence(dir.path() / "source", dir.path() / "every3", options);
  EXPECT_EQ(written.frames, 3u);
  EXPECT_EQ(written.images_written, 0u);
  EXPECT_FALSE(fs::exists(dir.path() / "every3" / "rgb"));  // the source's images, in place

  const auto source = open_dataset(dir.path() / "source");
  const auto derived = open_dataset(dir.path() / "every3");
  EXPECT_EQ(derived->format(), DatasetFormat::tum);
  ASSERT_EQ(derived->size(), 3u);
  EXPECT_EQ(derived->camera().intrinsics().fx, 20.0);  // camera.yaml copied
  for (std::size_t k = 0; k < 3; ++k) {
    EXPECT_DOUBLE_EQ(derived->timestamp(k), source->timestamp(3 * k));
    const Frame a = derived->frame(k), b = source->frame(3 * k);
    EXPECT_EQ(cv::norm(a.intensity, b.intensity, cv::NORM_INF), 0.0) << k;
    EXPECT_EQ(cv::norm(a.range, b.range, cv::NORM_INF), 0.0) << k;
  }
  // The ground truth over the frames' time span, at its own rate: all 7 poses.
  ASSERT_TRUE(derived->ground_truth());
  ASSERT_EQ(derived->ground_truth()->size(), 7u);
  EXPECT_EQ(derived->ground_truth()->at(3).T_world_cam.t, Vec3(3, 0, 0));
}

TEST(TumSubsequence, MaxFramesShortensTheFramesAndTheGroundTruth) {
  test::ScratchDir dir("tum_subsequence_max");
  write_source(dir.path() / "source");
  TumSubsequenceOptions options;
  options.step = 3;
  options.max_frames = 2;
  EXPECT_EQ(write_tum_subsequence(dir.path() / "source", dir.path() / "out", options).frames, 2u);
  const auto derived = open_dataset(dir.path() / "out");
  ASSERT_EQ(derived->size(), 2u);
  EXPECT_DOUBLE_EQ(derived->timestamp(1), 0.3);
  ASSERT_TRUE(derived->ground_truth());
  EXPECT_EQ(derived->ground_truth()->size(), 4u);  // 0 … 0.3 s
  EXPECT_EQ(derived->ground_truth()->back().T_world_cam.t, Vec3(3, 0, 0));
}

TEST(TumSubsequence, DegradedImagesHaveLessContrastAndAreBlurred) {
  test::ScratchDir dir("tum_subsequence_degraded");
  write_source(dir.path() / "source");
  TumSubsequenceOptions options;
  options.step = 2;
  options.contrast = 0.4;
  const TumSubsequence written =
      write_tum_subsequence(dir.path() / "source", dir.path() / "low", options);
  EXPECT_EQ(written.frames, 4u);
  EXPECT_EQ(written.images_written, 4u);
  EXPECT_TRUE(fs::exists(dir.path() / "low" / "rgb" / "2.png"));
  options.blur_sigma_px = 1.5;
  (void)write_tum_subsequence(dir.path() / "source", dir.path() / "blurred", options);

  const auto source = open_dataset(dir.path() / "source");
  const auto low = open_dataset(dir.path() / "low");
  const auto blurred = open_dataset(dir.path() / "blurred");
  ASSERT_EQ(low->size(), 4u);
  const Frame original = source->frame(2), a = low->frame(1), b = blurred->frame(1);
  EXPECT_NEAR(grey_std(a.intensity), 0.4 * grey_std(original.intensity), 1.0);
  EXPECT_NEAR(cv::mean(a.intensity)[0], cv::mean(original.intensity)[0], 1.0);
  EXPECT_LT(grey_std(b.intensity), 0.6 * grey_std(a.intensity));    // the 2 px squares smeared
  EXPECT_EQ(cv::norm(a.range, original.range, cv::NORM_INF), 0.0);  // depth as recorded
}

TEST(TumSubsequence, BadOptionsAndSourcesAreErrors) {
  test::ScratchDir dir("tum_subsequence_bad");
  write_source(dir.path() / "source");
  const auto write = [&](const TumSubsequenceOptions& o) {
    return write_tum_subsequence(dir.path() / "source", dir.path() / "out", o);
  };
  TumSubsequenceOptions step0;
  step0.step = 0;
  EXPECT_THROW((void)write(step0), ConfigError);
  TumSubsequenceOptions contrast;
  contrast.contrast = 1.5;
  EXPECT_THROW((void)write(contrast), ConfigError);
  TumSubsequenceOptions blur;
  blur.blur_sigma_px = -1.0;
  EXPECT_THROW((void)write(blur), ConfigError);
  TumSubsequenceOptions none;
  none.max_frames = 0;
  EXPECT_THROW((void)write(none), ConfigError);
  fs::create_directories(dir.path() / "empty");
  EXPECT_THROW((void)write_tum_subsequence(dir.path() / "empty", dir.path() / "out2", {}),
               InputError);
}

}  // namespace
}  // namespace ekfslam::io
