#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "ekfslam/core/error.hpp"
#include "ekfslam/frontend/feature_extractor.hpp"
#include "ekfslam/io/dataset.hpp"
#include "feature_scenes.hpp"
#include "support/test_data.hpp"

namespace ekfslam::frontend {
namespace {

using test::blob_texture;
using test::kSceneRange;
using test::plane_frame;

constexpr std::uint64_t kSeed = 20240611;

std::size_t count_if_pixel(const FrameFeatures& f, const auto& predicate) {
  std::size_t n = 0;
  for (const Keypoint& kp : f.keypoints) {
    const int u = static_cast<int>(std::lround(kp.pixel.x()));
    const int v = static_cast<int>(std::lround(kp.pixel.y()));
    if (predicate(u, v)) {
      ++n;
    }
  }
  return n;
}

// --- to_detector_image -------------------------------------------------------------------

/// 10 × 100 ramp 1…1000 (row-major), all valid.
cv::Mat ramp_16u() {
  cv::Mat ramp(10, 100, CV_16UC1);
  for (int i = 0; i < 1000; ++i) {
    ramp.at<std::uint16_t>(i / 100, i % 100) = static_cast<std::uint16_t>(i + 1);
  }
  return ramp;
}

std::uint8_t mapped(const cv::Mat& out, int value) {  // pixel that held `value` in ramp_16u()
  return out.at<std::uint8_t>((value - 1) / 100, (value - 1) % 100);
}

TEST(ToDetectorImage, PercentilesOfA16BitRampMapTo0And255) {
  // 1 %: rank round(0.01 · 999) = 10 → value 11; 99 %: rank 989 → value 990.
  const cv::Mat out = to_detector_image(ramp_16u(), IntensityMapping{});
  ASSERT_EQ(out.type(), CV_8UC1);
  ASSERT_EQ(out.size(), cv::Size(100, 10));
  EXPECT_EQ(mapped(out, 1), 0);
  EXPECT_EQ(mapped(out, 11), 0);
  EXPECT_EQ(mapped(out, 12), 0);  // 255 / 979 = 0.26 → 0
  EXPECT_EQ(mapped(out, 990), 255);
  EXPECT_EQ(mapped(out, 1000), 255);
  EXPECT_EQ(mapped(out, 500), std::lround(255.0 * 489.0 / 979.0));  // 127
  EXPECT_EQ(mapped(out, 989), std::lround(255.0 * 978.0 / 979.0));  // 254
}

TEST(ToDetectorImage, GammaBrightensTheMidtones) {
  IntensityMapping mapping;
  mapping.low_percentile = 0.0;     // value 1
  mapping.high_percentile = 100.0;  // value 1000
  mapping.gamma = 2.0;
  const cv::Mat out = to_detector_image(ramp_16u(), mapping);
  EXPECT_EQ(mapped(out, 1), 0);
  EXPECT_EQ(mapped(out, 1000), 255);
  EXPECT_EQ(mapped(out, 250), std::lround(255.0 * std::sqrt(249.0 / 999.0)));  // 127
  EXPECT_EQ(mapped(out, 500), std::lround(255.0 * std::sqrt(499.0 / 999.0)));  // 180
}

TEST(ToDetectorImage, ZeroPixelsAreLeftOutOfThePercentiles) {
  cv::Mat ramp = ramp_16u();
  cv::Mat with_holes(20, 100, CV_16UC1, cv::Scalar(0));  // half the pixels invalid
  ramp.copyTo(with_holes.rowRange(0, 10));
  const cv::Mat out = to_detector_image(with_holes, IntensityMapping{});
  const cv::Mat reference = to_detector_image(ramp, IntensityMapping{});
  EXPECT_EQ(cv::countNonZero(out.rowRange(0, 10) != reference), 0);
  EXPECT_EQ(cv::countNonZero(out.rowRange(10, 20)), 0);
}

TEST(ToDetectorImage, BlankAndSaturatedImagesGiveZeros) {
  for (const int value : {0, 1000, 65535}) {
    const cv::Mat flat(144, 176, CV_16UC1, cv::Scalar(value));
    const cv::Mat out = to_detector_image(flat, IntensityMapping{});
    ASSERT_EQ(out.type(), CV_8UC1);
    EXPECT_EQ(cv::countNonZero(out), 0) << "value " << value;
  }
}

TEST(ToDetectorImage, EightBitPassesThroughWithoutCopy) {
  const cv::Mat image = blob_texture(kSeed, 64, 48);
  const cv::Mat out = to_detector_image(image, IntensityMapping{});
  EXPECT_EQ(out.data, image.data);
}

TEST(ToDetectorImage, OtherTypesAreInputErrors) {
  EXPECT_THROW(to_detector_image(cv::Mat(4, 4, CV_32FC1, cv::Scalar(1)), {}), InputError);
  EXPECT_THROW(to_detector_image(cv::Mat(4, 4, CV_16UC3, cv::Scalar(1)), {}), InputError);
  EXPECT_THROW(to_detector_image(cv::Mat(4, 4, CV_8UC3, cv::Scalar(1)), {}), InputError);
}

TEST(ToDetectorImage, InvalidMappingIsAConfigError) {
  IntensityMapping m;
  m.gamma = 0.0;
  EXPECT_THROW(to_detector_image(ramp_16u(), m), ConfigError);
}

// --- FeatureExtractor configuration ----------------------------------------------------

std::string config_error(const FeatureConfig& config) {
  try {
    FeatureExtractor extractor(config);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(FeatureExtractor, InvalidConfigurationNamesTheField) {
  FeatureConfig c;
  c.min_confidence_ratio = 1.5;
  EXPECT_NE(config_error(c).find("min_confidence_ratio"), std::string::npos);
  c = {};
  c.min_confidence_ratio = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(config_error(c).find("min_confidence_ratio"), std::string::npos);
  c = {};
  c.intensity.low_percentile = 60.0;
  c.intensity.high_percentile = 40.0;
  EXPECT_NE(config_error(c).find("high_percentile"), std::string::npos);
  c = {};
  c.intensity.low_percentile = -1.0;
  EXPECT_NE(config_error(c).find("low_percentile"), std::string::npos);
  c = {};
  c.intensity.gamma = -2.0;
  EXPECT_NE(config_error(c).find("gamma"), std::string::npos);
  c = {};
  c.max_features = -1;
  EXPECT_NE(config_error(c).find("max_features"), std::string::npos);
  c = {};
  c.max_keypoints_per_kilopixel = -1.0;
  EXPECT_NE(config_error(c).find("max_keypoints_per_kilopixel"), std::string::npos);
  c = {};
  c.sift_octave_layers = 0;
  EXPECT_NE(config_error(c).find("sift_octave_layers"), std::string::npos);
  c = {};
  c.sift_edge_threshold = 0.0;
  EXPECT_NE(config_error(c).find("sift_edge_threshold"), std::string::npos);
  c = {};
  c.depth_edge_radius_px = -1;
  EXPECT_NE(config_error(c).find("depth_edge_radius_px"), std::string::npos);
  c = {};
  c.depth_edge_sigmas = 0.0;
  EXPECT_NE(config_error(c).find("depth_edge_sigmas"), std::string::npos);
  EXPECT_EQ(config_error(FeatureConfig{}), "");
}

TEST(FeatureExtractor, MalformedFramesAreInputErrors) {
  FeatureExtractor extractor(FeatureConfig{});
  io::Frame frame = plane_frame(blob_texture(kSeed));
  frame.range = cv::Mat(10, 10, CV_32FC1, cv::Scalar(1.0));
  EXPECT_THROW(extractor.extract(frame), InputError);
  frame = plane_frame(blob_texture(kSeed));
  frame.confidence = cv::Mat(frame.intensity.size(), CV_8UC1, cv::Scalar(1));
  EXPECT_THROW(extractor.extract(frame), InputError);
  frame = plane_frame(blob_texture(kSeed));
  frame.intensity = cv::Mat();
  EXPECT_THROW(extractor.extract(frame), InputError);
}

// --- extraction on a synthetic frame ------------------------------------------------------

TEST(FeatureExtractor, SiftKeypointsBackProjectOntoTheRangePlane) {
  FeatureExtractor extractor(FeatureConfig{});
  const io::Frame frame = plane_frame(blob_texture(kSeed));
  const FrameFeatures f = extractor.extract(frame);

  ASSERT_GT(f.keypoints.size(), 100u);
  EXPECT_EQ(f.detected, f.keypoints.size());
  EXPECT_EQ(f.dropped_invalid_range, 0u);
  EXPECT_EQ(f.dropped_low_confidence, 0u);
  EXPECT_EQ(f.descriptors.kind(), DescriptorKind::float_l2);
  EXPECT_EQ(f.descriptors.dimension(), 128u);
  EXPECT_EQ(f.descriptors.size(), f.keypoints.size());

  const auto k = test::scene_intrinsics();
  for (const Keypoint& kp : f.keypoints) {
    EXPECT_DOUBLE_EQ(kp.range, kSceneRange);
    EXPECT_NEAR(kp.p_cam.z(), kSceneRange, 1e-9);
    EXPECT_NEAR(kp.p_cam.x(), (kp.pixel.x() - k.cx) / k.fx * kSceneRange, 1e-9);
    EXPECT_NEAR(kp.p_cam.y(), (kp.pixel.y() - k.cy) / k.fy * kSceneRange, 1e-9);
    EXPECT_GT(kp.size, 0.0f);
  }
}

TEST(FeatureExtractor, RadialRangeIsTheDistanceAlongTheRay) {
  FeatureExtractor extractor(FeatureConfig{});
  const FrameFeatures f =
      extractor.extract(plane_frame(blob_texture(kSeed), camera::RangeType::radial));
  ASSERT_GT(f.keypoints.size(), 100u);
  const auto k = test::scene_intrinsics();
  for (const Keypoint& kp : f.keypoints) {
    EXPECT_NEAR(kp.p_cam.norm(), kSceneRange, 1e-9);
    EXPECT_NEAR(kp.p_cam.x() / kp.p_cam.z(), (kp.pixel.x() - k.cx) / k.fx, 1e-9);
  }
}

// Detection everywhere, so that every keypoint meets the drop rules after detection.
FeatureConfig unmasked() {
  FeatureConfig config;
  config.mask_unusable_pixels = false;
  return config;
}

TEST(FeatureExtractor, TheMaskKeepsTheDetectorOffUnusablePixels) {
  const cv::Mat image = blob_texture(kSeed);
  io::Frame frame = plane_frame(image);
  frame.range.colRange(0, 80).setTo(cv::Scalar(0.0));
  frame.confidence = cv::Mat(image.size(), CV_32FC1, cv::Scalar(6.0));
  frame.confidence.rowRange(0, 60).setTo(cv::Scalar(2.9));
  const FrameFeatures unmasked_result = FeatureExtractor(unmasked()).extract(frame);
  const FrameFeatures masked = FeatureExtractor(FeatureConfig{}).extract(frame);
  // Fewer keypoints are described, and none of those kept lies on an unusable pixel.
  EXPECT_LT(masked.detected, unmasked_result.detected);
  EXPECT_EQ(count_if_pixel(masked, [](int u, int v) { return u < 80 || v < 60; }), 0u);
  // What the mask leaves is what the drop rules would have kept (up to keypoints whose
  // neighbourhood the mask cut).
  EXPECT_GT(static_cast<double>(masked.keypoints.size()),
            0.8 * static_cast<double>(unmasked_result.keypoints.size()));
  EXPECT_EQ(masked.dropped_low_confidence, 0u);
}

TEST(FeatureExtractor, DropsKeypointsWithInvalidRangeAndCountsThem) {
  FeatureConfig config = unmasked();  // the drop logic after detection
  config.depth_edge_radius_px = 0;    // the invalid pixels' neighbours are kept
  FeatureExtractor extractor(config);
  const cv::Mat image = blob_texture(kSeed);
  const FrameFeatures all = extractor.extract(plane_frame(image));

  io::Frame frame = plane_frame(image);
  frame.range.colRange(0, 80).setTo(cv::Scalar(0.0));  // zero
  frame.range.rowRange(200, 240).setTo(cv::Scalar(std::numeric_limits<float>::quiet_NaN()));  // NaN
  const auto invalid = [](int u, int v) { return u < 80 || v >= 200; };
  const std::size_t expected = count_if_pixel(all, invalid);
  ASSERT_GT(expected, 20u);

  const FrameFeatures f = extractor.extract(frame);
  EXPECT_EQ(f.detected, all.detected);
  EXPECT_EQ(f.dropped_invalid_range, expected);
  EXPECT_EQ(f.dropped_low_confidence, 0u);
  EXPECT_EQ(f.keypoints.size(), all.keypoints.size() - expected);
  EXPECT_EQ(f.descriptors.size(), f.keypoints.size());
  EXPECT_EQ(count_if_pixel(f, invalid), 0u);
}

TEST(FeatureExtractor, DropsKeypointsOnADepthStepAndCountsThem) {
  // The plane steps from 2 m to 3 m at column 160: a keypoint whose rounded pixel is within
  // depth_edge_radius_px (2) of the step is dropped, every other one kept with its range.
  FeatureConfig on;
  on.depth_edge_radius_px = 2;
  on.depth_edge_sigmas = 3.0;
  const cv::Mat image = blob_texture(kSeed);
  io::Frame frame = plane_frame(image);
  frame.range.setTo(cv::Scalar(2.0));
  frame.range.colRange(160, frame.range.cols).setTo(cv::Scalar(3.0));
  const FrameFeatures all = FeatureExtractor(FeatureConfig{}).extract(frame);  // off
  const auto near_step = [](int u, int) { return u >= 158 && u <= 161; };
  const std::size_t expected = count_if_pixel(all, near_step);
  ASSERT_GT(expected, 0u);
  EXPECT_EQ(all.dropped_depth_edge, 0u);

  const FrameFeatures f = FeatureExtractor(on).extract(frame);
  EXPECT_EQ(f.detected, all.detected);
  EXPECT_EQ(f.dropped_depth_edge, expected);
  EXPECT_EQ(f.keypoints.size(), all.keypoints.size() - expected);
  EXPECT_EQ(f.descriptors.size(), f.keypoints.size());
  EXPECT_EQ(count_if_pixel(f, near_step), 0u);

  // A step within the range noise (3 σ at 2 m = 3 · (1 cm + 0.5 % · 2 m) = 6 cm) is surface
  // texture, not an edge.
  frame.range.colRange(160, frame.range.cols).setTo(cv::Scalar(2.05));
  EXPECT_EQ(FeatureExtractor(on).extract(frame).dropped_depth_edge, 0u);
}

TEST(FeatureExtractor, DropsKeypointsBelowTheConfidenceRatio) {
  FeatureExtractor extractor(
      unmasked());  // the drop logic after detection  // ratio 0.5 (SPEC §2.2)
  const cv::Mat image = blob_texture(kSeed);
  const FrameFeatures all = extractor.extract(plane_frame(image));

  io::Frame frame = plane_frame(image);
  frame.confidence = cv::Mat(image.size(), CV_32FC1, cv::Scalar(6.0));  // max 6
  frame.confidence.rowRange(0, 60).setTo(cv::Scalar(2.9));              // < 3: dropped
  frame.confidence.rowRange(60, 120).setTo(cv::Scalar(3.0));            // = 3: kept
  frame.range.colRange(300, 320).setTo(cv::Scalar(0.0));                // invalid range first
  const auto low = [](int u, int v) { return v < 60 && u < 300; };
  const auto no_range = [](int u, int) { return u >= 300; };

  const FrameFeatures f = extractor.extract(frame);
  const std::size_t expected_low = count_if_pixel(all, low);
  const std::size_t expected_range = count_if_pixel(all, no_range);
  ASSERT_GT(expected_low, 10u);
  EXPECT_EQ(f.dropped_low_confidence, expected_low);
  EXPECT_EQ(f.dropped_invalid_range, expected_range);
  EXPECT_EQ(f.keypoints.size(), all.keypoints.size() - expected_low - expected_range);
  EXPECT_EQ(count_if_pixel(f, low), 0u);
  EXPECT_GT(count_if_pixel(f, [](int, int v) { return v >= 60 && v < 120; }), 0u);

  FeatureConfig keep_all = unmasked();
  keep_all.min_confidence_ratio = 0.0;
  const FrameFeatures g = FeatureExtractor(keep_all).extract(frame);
  EXPECT_EQ(g.dropped_low_confidence, 0u);
}

TEST(FeatureExtractor, SensorPointsAreUsedWhenPresent) {
  FeatureExtractor extractor(unmasked());  // the drop logic after detection
  io::Frame frame = plane_frame(blob_texture(kSeed));
  frame.points.create(frame.intensity.size(), CV_32FC3);
  for (int v = 0; v < frame.points.rows; ++v) {
    for (int u = 0; u < frame.points.cols; ++u) {
      frame.points.at<cv::Vec3f>(v, u) = cv::Vec3f(0.01f * u, 0.02f * v, 3.0f);
    }
  }
  frame.points.colRange(0, 100).setTo(cv::Scalar(0, 0, 0));  // invalid sensor points
  const FrameFeatures all = extractor.extract(plane_frame(blob_texture(kSeed)));
  const std::size_t expected_invalid = count_if_pixel(all, [](int u, int) { return u < 100; });
  ASSERT_GT(expected_invalid, 20u);

  const FrameFeatures f = extractor.extract(frame);
  EXPECT_EQ(f.dropped_invalid_range, expected_invalid);
  ASSERT_GT(f.keypoints.size(), 50u);
  for (const Keypoint& kp : f.keypoints) {
    const double u = std::round(kp.pixel.x());
    const double v = std::round(kp.pixel.y());
    EXPECT_NEAR(kp.p_cam.x(), 0.01 * u, 1e-6);
    EXPECT_NEAR(kp.p_cam.y(), 0.02 * v, 1e-6);
    EXPECT_NEAR(kp.p_cam.z(), 3.0, 1e-6);
  }
}

TEST(FeatureExtractor, OrbGivesBinaryDescriptors) {
  FeatureConfig config;
  config.type = FeatureType::orb;
  FeatureExtractor extractor(config);
  const FrameFeatures f = extractor.extract(plane_frame(blob_texture(kSeed)));
  ASSERT_GT(f.keypoints.size(), 100u);
  EXPECT_LE(f.detected, 500u);  // max_features 0 → ORB's 500
  EXPECT_EQ(f.descriptors.kind(), DescriptorKind::binary_hamming);
  EXPECT_EQ(f.descriptors.dimension(), 32u);
  EXPECT_EQ(f.descriptors.size(), f.keypoints.size());
  for (const Keypoint& kp : f.keypoints) {
    EXPECT_NEAR(kp.p_cam.z(), kSceneRange, 1e-9);
  }

  config.max_features = 50;
  const FrameFeatures few = FeatureExtractor(config).extract(plane_frame(blob_texture(kSeed)));
  EXPECT_LE(few.detected, 50u);
  EXPECT_GT(few.detected, 0u);
}

TEST(FeatureExtractor, SixteenBitIntensityIsStretchedForTheDetector) {
  cv::Mat image16;
  blob_texture(kSeed).convertTo(image16, CV_16UC1, 12.0, 100.0);
  const FrameFeatures f = FeatureExtractor(FeatureConfig{}).extract(plane_frame(image16));
  EXPECT_GT(f.keypoints.size(), 100u);
}

TEST(FeatureExtractor, BlankAndSaturatedImagesGiveNoKeypoints) {
  for (const FeatureType type : {FeatureType::sift, FeatureType::orb}) {
    FeatureConfig config;
    config.type = type;
    FeatureExtractor extractor(config);
    const cv::Size size(176, 144);
    for (const cv::Mat& image :
         {cv::Mat(size, CV_8UC1, cv::Scalar(0)), cv::Mat(size, CV_8UC1, cv::Scalar(255)),
          cv::Mat(size, CV_16UC1, cv::Scalar(0)), cv::Mat(size, CV_16UC1, cv::Scalar(65535))}) {
      FrameFeatures f;
      ASSERT_NO_THROW(f = extractor.extract(plane_frame(image)));
      EXPECT_EQ(f.keypoints.size(), 0u);
      EXPECT_TRUE(f.descriptors.empty());
      EXPECT_EQ(f.descriptors.kind(), type == FeatureType::sift ? DescriptorKind::float_l2
                                                                : DescriptorKind::binary_hamming);
    }
  }
}

TEST(FeatureExtractor, IsMovable) {
  FeatureConfig config;
  config.type = FeatureType::orb;
  FeatureExtractor a(config);
  FeatureExtractor b(std::move(a));
  EXPECT_EQ(b.config().type, FeatureType::orb);
  FeatureExtractor c(FeatureConfig{});
  c = std::move(b);
  EXPECT_EQ(c.config().type, FeatureType::orb);
  EXPECT_GT(c.extract(plane_frame(blob_texture(kSeed))).keypoints.size(), 0u);
}

// --- real data ----------------------------------------------------------------------------

TEST(FeatureExtractorRealData, Sr4000FrameGivesKeypoints) {
  EKFSLAM_REQUIRE_SHARED_DATA(dir, "sr4000_samples/Y1");
  const auto dataset = io::open_dataset(dir);
  const io::Frame frame = dataset->frame(0);
  ASSERT_EQ(frame.intensity.type(), CV_16UC1);
  ASSERT_FALSE(frame.confidence.empty());
  ASSERT_FALSE(frame.points.empty());
  const FrameFeatures f = FeatureExtractor(FeatureConfig{}).extract(frame);
  EXPECT_GT(f.keypoints.size(), 30u);
  EXPECT_EQ(f.detected, f.keypoints.size() + f.dropped_invalid_range + f.dropped_low_confidence +
                            f.dropped_depth_edge);
  for (const Keypoint& kp : f.keypoints) {
    EXPECT_GT(kp.p_cam.z(), 0.1);
    EXPECT_LT(kp.p_cam.z(), 10.0);
  }
}

}  // namespace
}  // namespace ekfslam::frontend

namespace ekfslam::frontend {
namespace {

TEST(FeatureExtractorScaling, DownscaledDetectionMapsKeypointsBackToFullResolution) {
  // B is A upscaled 2×: detecting on B downscaled to 320 px must find A's keypoints at
  // their full-resolution pixels, x_B = 2 x_A + 0.5 (pixel centres).
  const cv::Mat a = test::blob_texture(41);
  cv::Mat b;
  cv::resize(a, b, cv::Size(), 2.0, 2.0, cv::INTER_LINEAR);
  camera::CameraIntrinsics K = test::scene_intrinsics();
  K.width *= 2;
  K.height *= 2;
  K.fx *= 2;
  K.fy *= 2;
  K.cx = 2 * K.cx + 0.5;
  K.cy = 2 * K.cy + 0.5;
  io::Frame frame_b{camera::PinholeCamera(K)};
  frame_b.intensity = b;
  frame_b.range = cv::Mat(b.size(), CV_32FC1, cv::Scalar(test::kSceneRange));

  FeatureConfig full;
  full.detection_max_width = 0;
  const FrameFeatures fa = FeatureExtractor(full).extract(test::plane_frame(a));
  const FrameFeatures fb = FeatureExtractor(FeatureConfig{}).extract(frame_b);  // max 320
  ASSERT_GT(fb.keypoints.size(), 50u);
  std::size_t found = 0;
  for (const Keypoint& kb : fb.keypoints) {
    const Vec2 in_a = (kb.pixel + Vec2(0.5, 0.5)) / 2.0 - Vec2(0.5, 0.5);
    for (const Keypoint& ka : fa.keypoints) {
      if ((ka.pixel - in_a).norm() < 0.15) {
        ++found;
        break;
      }
    }
  }
  // Measured: 66 % within 0.15 px with the pixel-centre mapping, 4 % without the ±0.5.
  EXPECT_GT(static_cast<double>(found), 0.5 * static_cast<double>(fb.keypoints.size()))
      << found << " of " << fb.keypoints.size();
  // and the 3-D points follow the full-resolution camera: the plane at kSceneRange
  for (const Keypoint& kb : fb.keypoints) {
    EXPECT_NEAR(kb.p_cam.z(), test::kSceneRange, 1e-9);
  }
}

}  // namespace
}  // namespace ekfslam::frontend

namespace ekfslam::frontend {
namespace {

TEST(FeatureExtractorAdaptive, AFrameWithTooFewKeypointsIsDetectedAgainMoreSensitively) {
  // A faint texture: a tenth of the blob texture's contrast.
  cv::Mat faint;
  test::blob_texture(43).convertTo(faint, CV_8UC1, 0.1, 115.0);
  const io::Frame frame = test::plane_frame(faint);
  FeatureConfig single;
  single.min_keypoints = 0;
  const FrameFeatures one_pass = FeatureExtractor(single).extract(frame);
  EXPECT_EQ(one_pass.detection_passes, 1);

  FeatureConfig adaptive;
  adaptive.min_keypoints = static_cast<int>(one_pass.keypoints.size()) + 1;
  const FrameFeatures more = FeatureExtractor(adaptive).extract(frame);
  EXPECT_GE(more.detection_passes, 2);
  EXPECT_GT(more.keypoints.size(), one_pass.keypoints.size());
  EXPECT_EQ(more.descriptors.size(), more.keypoints.size());

  // Enough keypoints: one pass, the same keypoints as without adaptive detection.
  adaptive.min_keypoints = static_cast<int>(one_pass.keypoints.size());
  const FrameFeatures enough = FeatureExtractor(adaptive).extract(frame);
  EXPECT_EQ(enough.detection_passes, 1);
  ASSERT_EQ(enough.keypoints.size(), one_pass.keypoints.size());
  for (std::size_t i = 0; i < enough.keypoints.size(); ++i) {
    EXPECT_EQ(enough.keypoints[i].pixel, one_pass.keypoints[i].pixel);
  }
}

TEST(SiftKeypointBudget, FollowsTheDetectedAreaAndMaxFeatures) {
  FeatureConfig c;
  EXPECT_EQ(sift_keypoint_budget(c, 176.0 * 144.0), 0);  // the default: no budget
  c.max_keypoints_per_kilopixel = 6.0;
  EXPECT_EQ(sift_keypoint_budget(c, 176.0 * 144.0), 152);
  EXPECT_EQ(sift_keypoint_budget(c, 320.0 * 240.0), 460);
  EXPECT_EQ(sift_keypoint_budget(c, 10.0), 1);  // never 0, which would mean "all"
  c.max_features = 100;
  EXPECT_EQ(sift_keypoint_budget(c, 176.0 * 144.0), 100);  // the smaller of the two
  EXPECT_EQ(sift_keypoint_budget(c, 100.0 * 100.0), 60);
  c.max_keypoints_per_kilopixel = 0.0;
  EXPECT_EQ(sift_keypoint_budget(c, 176.0 * 144.0), 100);
  c.max_features = 0;
  EXPECT_EQ(sift_keypoint_budget(c, 176.0 * 144.0), 0);  // no limit
}

TEST(FeatureExtractorBudget, ATexturedFrameKeepsItsStrongestKeypointsWithinTheBudget) {
  const io::Frame frame = test::plane_frame(test::blob_texture(kSeed));
  FeatureConfig unlimited;
  unlimited.max_keypoints_per_kilopixel = 0.0;
  const FrameFeatures all = FeatureExtractor(unlimited).extract(frame);

  // A budget of half the keypoints the frame has.
  const double pixels = static_cast<double>(frame.intensity.total());
  FeatureConfig budgeted;
  budgeted.max_keypoints_per_kilopixel =
      0.5 * static_cast<double>(all.keypoints.size()) * 1000.0 / pixels;
  const int budget = sift_keypoint_budget(budgeted, pixels);
  ASSERT_GT(budget, 50);
  const FrameFeatures kept = FeatureExtractor(budgeted).extract(frame);
  EXPECT_LE(kept.detected, static_cast<std::size_t>(budget));
  EXPECT_GE(kept.detected, static_cast<std::size_t>(budget) * 9 / 10);
  EXPECT_EQ(kept.descriptors.size(), kept.keypoints.size());

  // They are the strongest of the unlimited detection, at the same pixels.
  std::vector<float> responses;
  for (const Keypoint& kp : all.keypoints) {
    responses.push_back(kp.response);
  }
  std::sort(responses.begin(), responses.end(), std::greater<>());
  const float weakest_allowed = responses[static_cast<std::size_t>(budget) - 1];
  for (const Keypoint& kp : kept.keypoints) {
    EXPECT_GE(kp.response, weakest_allowed);
    const bool found = std::any_of(all.keypoints.begin(), all.keypoints.end(),
                                   [&](const Keypoint& a) { return a.pixel == kp.pixel; });
    EXPECT_TRUE(found) << kp.pixel.transpose();
  }
}

TEST(FeatureExtractorBudget, CountsTheUsablePixelsOnly) {
  // OpenCV's SIFT keeps its strongest keypoints before it applies the mask: with half of the
  // frame unusable, the budget must still buy usable keypoints, not half of them.
  io::Frame frame = test::plane_frame(test::blob_texture(kSeed));
  frame.confidence = cv::Mat(frame.intensity.size(), CV_32FC1, cv::Scalar(6.0));
  frame.confidence.rowRange(0, frame.intensity.rows / 2).setTo(cv::Scalar(1.0));  // < 0.5 · max
  FeatureConfig unlimited;
  const FrameFeatures all = FeatureExtractor(unlimited).extract(frame);

  FeatureConfig budgeted;
  budgeted.max_features = static_cast<int>(all.keypoints.size() / 2);
  ASSERT_GT(budgeted.max_features, 50);
  const FrameFeatures kept = FeatureExtractor(budgeted).extract(frame);
  EXPECT_LE(kept.keypoints.size(), all.keypoints.size());
  // Measured: 110 usable keypoints for a budget of 121 (57 when OpenCV is given the budget).
  EXPECT_GE(kept.keypoints.size(), static_cast<std::size_t>(budgeted.max_features) * 8 / 10);
  EXPECT_LE(kept.keypoints.size(), static_cast<std::size_t>(budgeted.max_features) * 12 / 10);
  EXPECT_EQ(kept.dropped_low_confidence, 0u);  // the mask kept the detector off them
}

}  // namespace
}  // namespace ekfslam::frontend
