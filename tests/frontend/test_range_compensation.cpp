// The amplitude without the sensor's own light's range falloff (frontend/range_compensation.hpp)
// and the detector image built on it (frontend::to_detector_image's frame overload).

#include "ekfslam/frontend/range_compensation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>

#include <opencv2/core.hpp>

#include "ekfslam/core/error.hpp"
#include "ekfslam/frontend/feature_extractor.hpp"
#include "feature_scenes.hpp"

namespace ekfslam::frontend {
namespace {

using test::blob_texture;
using test::plane_frame;
using test::scene_intrinsics;

constexpr std::uint64_t kSeed = 20261224;

/// The albedo in (0, 1] of the blob texture (its 8-bit grey / 255, at least 1/255).
double albedo(const cv::Mat& texture, int u, int v) {
  return std::max(1, static_cast<int>(texture.at<std::uint8_t>(v, u))) / 255.0;
}

/// An active sensor's amplitude of `texture` over the distances `d` (radial, metres):
/// A = 30000 · ρ / d², rounded to 16 bits.
cv::Mat amplitude_of(const cv::Mat& texture, const cv::Mat& d) {
  cv::Mat a(texture.size(), CV_16UC1);
  for (int v = 0; v < a.rows; ++v) {
    for (int u = 0; u < a.cols; ++u) {
      const double r = d.at<float>(v, u);
      a.at<std::uint16_t>(v, u) =
          static_cast<std::uint16_t>(std::lround(30000.0 * albedo(texture, u, v) / (r * r)));
    }
  }
  return a;
}

/// A surface that recedes from 0.8 m on the left to 0.8 + slope · width m on the right.
cv::Mat receding(const cv::Size& size, double slope) {
  cv::Mat d(size, CV_32FC1);
  for (int v = 0; v < d.rows; ++v) {
    for (int u = 0; u < d.cols; ++u) {
      d.at<float>(v, u) = static_cast<float>(0.8 + slope * u);
    }
  }
  return d;
}

TEST(RangeCompensation, AnAmplitudeTimesTheSquaredRangeIsProportionalToTheAlbedo) {
  const cv::Mat texture = blob_texture(kSeed);
  const cv::Mat d = receding(texture.size(), 0.01);  // 0.8 … 4 m: the amplitude falls 25×
  const cv::Mat out =
      range_compensated_amplitude(amplitude_of(texture, d), d, camera::RangeType::radial,
                                  camera::PinholeCamera(scene_intrinsics()));
  ASSERT_EQ(out.type(), CV_16UC1);
  double largest = 0.0, smallest_ratio = 1e9, largest_ratio = 0.0;
  for (int v = 0; v < out.rows; ++v) {
    for (int u = 0; u < out.cols; ++u) {
      largest = std::max(largest, static_cast<double>(out.at<std::uint16_t>(v, u)));
      if (albedo(texture, u, v) > 0.2) {  // rounding of dark far pixels aside
        const double ratio = out.at<std::uint16_t>(v, u) / albedo(texture, u, v);
        smallest_ratio = std::min(smallest_ratio, ratio);
        largest_ratio = std::max(largest_ratio, ratio);
      }
    }
  }
  EXPECT_EQ(largest, 65535.0);  // rescaled to the full 16 bits
  // The same factor everywhere: within the amplitude's rounding (±0.5 of ≥ 375 at 4 m).
  EXPECT_LT(largest_ratio / smallest_ratio, 1.005);
}

TEST(RangeCompensation, AZDepthIsTurnedIntoEachPixelsRadialDistance) {
  // A fronto-parallel plane at z = 2 m: the radial distance grows towards the corners, and
  // so does the falloff of a uniform albedo's amplitude.
  const camera::CameraIntrinsics K = scene_intrinsics();
  const cv::Size size(K.width, K.height);
  const cv::Mat z(size, CV_32FC1, cv::Scalar(2.0));
  cv::Mat radial(size, CV_32FC1), a(size, CV_16UC1);
  for (int v = 0; v < size.height; ++v) {
    for (int u = 0; u < size.width; ++u) {
      const double x = (u - K.cx) / K.fx, y = (v - K.cy) / K.fy;
      radial.at<float>(v, u) = static_cast<float>(2.0 * std::sqrt(1.0 + x * x + y * y));
      const double r = radial.at<float>(v, u);
      a.at<std::uint16_t>(v, u) = static_cast<std::uint16_t>(std::lround(40000.0 / (r * r)));
    }
  }
  const camera::PinholeCamera camera(K);
  const cv::Mat from_z = range_compensated_amplitude(a, z, camera::RangeType::z_depth, camera);
  const cv::Mat from_radial =
      range_compensated_amplitude(a, radial, camera::RangeType::radial, camera);
  double lo = 1e9, hi = 0.0, differs = 0.0;
  for (int v = 0; v < size.height; ++v) {
    for (int u = 0; u < size.width; ++u) {
      const double c = from_z.at<std::uint16_t>(v, u);
      lo = std::min(lo, c);
      hi = std::max(hi, c);
      differs = std::max(differs, std::abs(c - from_radial.at<std::uint16_t>(v, u)));
    }
  }
  EXPECT_LT(hi / lo, 1.001);  // flat: the falloff is gone
  EXPECT_LE(differs, 2.0);    // the same as from the radial distances (float rounding)
  // Uncompensated, the corners are 1 / (1 + x² + y²) ≈ 0.73 of the centre.
  EXPECT_LT(a.at<std::uint16_t>(0, 0) / static_cast<double>(a.at<std::uint16_t>(119, 159)), 0.8);
}

TEST(RangeCompensation, APixelWithoutRangeTakesTheMedianFalloffAndNoRangeAtAllChangesNothing) {
  cv::Mat a(1, 5, CV_16UC1), d(1, 5, CV_32FC1);
  const float ranges[] = {1.0f, 2.0f, 0.0f, std::numeric_limits<float>::quiet_NaN(), 3.0f};
  for (int u = 0; u < 5; ++u) {
    a.at<std::uint16_t>(0, u) = 1000;
    d.at<float>(0, u) = ranges[u];
  }
  const camera::PinholeCamera camera(scene_intrinsics());
  const cv::Mat out = range_compensated_amplitude(a, d, camera::RangeType::radial, camera);
  // A · d² = 1000, 4000, (median 4) 4000, 4000, 9000; scaled so that 9000 → 65535.
  const double s = 65535.0 / 9000.0;
  EXPECT_EQ(out.at<std::uint16_t>(0, 0), std::lround(1000 * s));
  EXPECT_EQ(out.at<std::uint16_t>(0, 1), std::lround(4000 * s));
  EXPECT_EQ(out.at<std::uint16_t>(0, 2), std::lround(4000 * s));
  EXPECT_EQ(out.at<std::uint16_t>(0, 3), std::lround(4000 * s));
  EXPECT_EQ(out.at<std::uint16_t>(0, 4), 65535);

  const cv::Mat none(1, 5, CV_32FC1, cv::Scalar(0));
  const cv::Mat same = range_compensated_amplitude(a, none, camera::RangeType::radial, camera);
  EXPECT_EQ(cv::countNonZero(same != a), 0);
}

TEST(RangeCompensation, RejectsWrongTypesAndSizes) {
  const camera::PinholeCamera camera(scene_intrinsics());
  const cv::Mat a(4, 4, CV_16UC1, cv::Scalar(1)), d(4, 4, CV_32FC1, cv::Scalar(1));
  EXPECT_THROW(static_cast<void>(range_compensated_amplitude(cv::Mat(4, 4, CV_8UC1, cv::Scalar(1)),
                                                             d, camera::RangeType::radial, camera)),
               InputError);
  EXPECT_THROW(static_cast<void>(range_compensated_amplitude(
                   a, cv::Mat(4, 4, CV_16UC1, cv::Scalar(1)), camera::RangeType::radial, camera)),
               InputError);
  EXPECT_THROW(static_cast<void>(range_compensated_amplitude(
                   a, cv::Mat(4, 5, CV_32FC1, cv::Scalar(1)), camera::RangeType::radial, camera)),
               InputError);
}

/// The mapping with the amplitude as the sensor gives it (the default is `automatic`).
IntensityMapping uncompensated() {
  IntensityMapping m;
  m.range_compensation = RangeCompensation::none;
  return m;
}

/// The largest absolute difference of two 8-bit images.
double max_difference(const cv::Mat& a, const cv::Mat& b) {
  double m = 0.0;
  cv::minMaxLoc(cv::abs(a - b) + cv::abs(b - a), nullptr, &m);
  return m;
}

TEST(RangeCompensation, TheDetectorSeesTheSameSurfaceWhereverItsShadingComesFrom) {
  // One texture on two surfaces receding at different slopes, as a turning camera sees one
  // wall: the amplitudes differ by a 1/d² shading; the compensated detector images do not.
  const cv::Mat texture = blob_texture(kSeed);
  io::Frame steep = plane_frame(cv::Mat(), camera::RangeType::radial);
  io::Frame shallow = plane_frame(cv::Mat(), camera::RangeType::radial);
  steep.range = receding(texture.size(), 0.01);
  shallow.range = receding(texture.size(), 0.002);
  steep.intensity = amplitude_of(texture, steep.range);
  shallow.intensity = amplitude_of(texture, shallow.range);

  IntensityMapping compensate;
  compensate.range_compensation = RangeCompensation::squared;
  EXPECT_LE(
      max_difference(to_detector_image(steep, compensate), to_detector_image(shallow, compensate)),
      2.0);
  EXPECT_GT(max_difference(to_detector_image(steep, uncompensated()),
                           to_detector_image(shallow, uncompensated())),
            100.0);
  // Without the option the frame overload is the image overload.
  EXPECT_EQ(max_difference(to_detector_image(steep, uncompensated()),
                           to_detector_image(steep.intensity, uncompensated())),
            0.0);
}

TEST(RangeCompensation, AColourCamerasImageIsNeverCompensated) {
  const io::Frame frame = plane_frame(blob_texture(kSeed));  // 8-bit grey over a 2 m plane
  IntensityMapping compensate;
  compensate.range_compensation = RangeCompensation::squared;
  EXPECT_EQ(max_difference(to_detector_image(frame, compensate), frame.intensity), 0.0);
}

TEST(RangeCompensation, TheFalloffExponentOfARawReturnIsMinusTwoAndOfACompensatedOneZero) {
  const cv::Mat texture = blob_texture(kSeed);
  const cv::Mat d = receding(texture.size(), 0.01);
  const camera::PinholeCamera camera(scene_intrinsics());
  const cv::Mat raw = amplitude_of(texture, d);
  // The albedo hardly depends on the distance here (the texture's own trend along the ramp
  // is 0.06), so the slope is the falloff's; compensating adds exactly 2.
  const double beta_raw = amplitude_falloff_exponent(raw, d, camera::RangeType::radial, camera);
  EXPECT_NEAR(beta_raw, -2.0, 0.1);
  const cv::Mat flat = range_compensated_amplitude(raw, d, camera::RangeType::radial, camera);
  const double beta_flat = amplitude_falloff_exponent(flat, d, camera::RangeType::radial, camera);
  EXPECT_NEAR(beta_flat, 0.0, 0.1);
  EXPECT_NEAR(beta_flat - beta_raw, 2.0, 1e-3);
  // A wall at one distance says nothing about the falloff; nor do too few valid pixels.
  const cv::Mat wall(texture.size(), CV_32FC1, cv::Scalar(2.0));
  EXPECT_TRUE(std::isnan(amplitude_falloff_exponent(raw, wall, camera::RangeType::radial, camera)));
  cv::Mat few(texture.size(), CV_32FC1, cv::Scalar(0.0));
  d(cv::Rect(0, 0, 9, 9)).copyTo(few(cv::Rect(0, 0, 9, 9)));  // 81 pixels
  EXPECT_TRUE(std::isnan(amplitude_falloff_exponent(raw, few, camera::RangeType::radial, camera)));
}

TEST(FalloffVote, FollowsTheMedianOfTheRecentFramesSoThatOneOddFrameDoesNotFlipIt) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  FalloffVote raw;
  EXPECT_FALSE(raw.compensate(nan));  // nothing measured yet
  EXPECT_TRUE(raw.compensate(-2.9));
  EXPECT_TRUE(raw.compensate(-3.1));
  EXPECT_TRUE(raw.compensate(-0.9));  // one frame above the midpoint
  EXPECT_TRUE(raw.compensate(nan));   // not measured: the vote stands
  FalloffVote converted;
  EXPECT_FALSE(converted.compensate(1.1));
  EXPECT_FALSE(converted.compensate(-1.5));
  EXPECT_FALSE(converted.compensate(0.9));
  // A window of one follows each frame; a sensor that changes mode is followed.
  FalloffVote one(1);
  EXPECT_TRUE(one.compensate(-2.0));
  EXPECT_FALSE(one.compensate(0.5));
  FalloffVote changes(3);
  for (int k = 0; k < 3; ++k) {
    static_cast<void>(changes.compensate(1.0));
  }
  EXPECT_FALSE(changes.compensate(-2.0));
  EXPECT_TRUE(changes.compensate(-2.0));
  EXPECT_THROW(FalloffVote(0), std::invalid_argument);
}

TEST(RangeCompensation, AutomaticCompensatesARawReturnAndLeavesACompensatedOne) {
  const cv::Mat texture = blob_texture(kSeed);
  io::Frame raw = plane_frame(cv::Mat(), camera::RangeType::radial);
  raw.range = receding(texture.size(), 0.01);
  raw.intensity = amplitude_of(texture, raw.range);
  io::Frame converted = raw;
  converted.intensity =
      range_compensated_amplitude(raw.intensity, raw.range, camera::RangeType::radial, raw.camera);
  IntensityMapping automatic;
  automatic.range_compensation = RangeCompensation::automatic;

  const DetectorImage from_raw = detector_image(raw, automatic);
  EXPECT_TRUE(from_raw.range_compensated);
  EXPECT_NEAR(from_raw.falloff_exponent, -2.0, 0.1);
  const DetectorImage from_converted = detector_image(converted, automatic);
  EXPECT_FALSE(from_converted.range_compensated);
  // Both end as the same image: the falloff removed once, by us or by the sensor.
  EXPECT_LE(max_difference(from_raw.image, from_converted.image), 2.0);

  // The extractor decides over the frames it has seen: the same in both cases here.
  FeatureConfig config;
  config.intensity = automatic;
  FeatureExtractor extractor(config);
  EXPECT_TRUE(extractor.extract(raw).range_compensated);
  const FrameFeatures again = extractor.extract(raw);
  EXPECT_TRUE(again.range_compensated);
  EXPECT_NEAR(again.amplitude_falloff, -2.0, 0.1);
  FeatureExtractor other(config);
  EXPECT_FALSE(other.extract(converted).range_compensated);
  // `none` measures nothing; `automatic` is the default.
  EXPECT_EQ(IntensityMapping{}.range_compensation, RangeCompensation::automatic);
  EXPECT_TRUE(std::isnan(detector_image(raw, uncompensated()).falloff_exponent));
}

}  // namespace
}  // namespace ekfslam::frontend
