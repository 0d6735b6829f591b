#include "ekfslam/viz/overlay.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "ekfslam/core/error.hpp"
#include "ekfslam/viz/colors.hpp"
#include "viz_fixtures.hpp"

namespace ekfslam::viz {
namespace {

using pipeline::FeatureRecord;
using pipeline::FeatureStatus;

constexpr int kScale = 3;
constexpr int kGrey = 128;
const double kGate = 9.2103;  // χ²₂(0.99), the default search gate

cv::Vec3b bgr(const cv::Scalar& s) {
  return cv::Vec3b(static_cast<std::uint8_t>(s[0]), static_cast<std::uint8_t>(s[1]),
                   static_cast<std::uint8_t>(s[2]));
}

// The canvas pixel of image pixel (u, v) at scale 3: centres map to centres of 3×3 blocks.
cv::Point at(double u, double v) {
  return {static_cast<int>(std::lround((u + 0.5) * kScale - 0.5)),
          static_cast<int>(std::lround((v + 0.5) * kScale - 0.5))};
}

// Whether a pixel within `radius` of p has the colour.
bool color_near(const cv::Mat& canvas, const cv::Point& p, const cv::Scalar& color,
                int radius = 1) {
  for (int dv = -radius; dv <= radius; ++dv) {
    for (int du = -radius; du <= radius; ++du) {
      if (canvas.at<cv::Vec3b>(p.y + dv, p.x + du) == bgr(color)) {
        return true;
      }
    }
  }
  return false;
}

FeatureRecord predicted(std::uint64_t id, FeatureStatus status, double u, double v, Mat2 S) {
  FeatureRecord f;
  f.id = id;
  f.status = status;
  f.predicted_pixel = Vec2(u, v);
  f.S = S;
  f.p_world_feature = Vec3(0.1 * static_cast<double>(id), 0.0, 2.0);
  return f;
}

Mat2 diagonal(double a, double b) {
  return Vec2(a, b).asDiagonal();
}

class OverlayOfAHandMadeStep : public ::testing::Test {
 protected:
  OverlayOfAHandMadeStep() : frame_(test::flat_frame(60, 40, 50.0, kGrey, 2.0f)) {
    config_.image_scale = kScale;
    step_.timestamp = 1.5;
    pipeline::FilterDiagnostics diag;
    // S = diag(4, 1): semi-axes √(9.21·4) = 6.07 px along u and √9.21 = 3.03 px along v.
    diag.features.push_back(
        predicted(0, FeatureStatus::low_innovation_inlier, 10, 10, diagonal(4.0, 1.0)));
    diag.features.push_back(
        predicted(1, FeatureStatus::high_innovation_inlier, 40, 10, diagonal(1.0, 1.0)));
    diag.features.push_back(predicted(2, FeatureStatus::unmatched, 10, 30, diagonal(1.0, 1.0)));
    diag.features.push_back(predicted(3, FeatureStatus::outlier, 40, 30, diagonal(1.0, 1.0)));
    // Not predicted at this step: in the map, not on the image.
    diag.features.push_back(predicted(4, FeatureStatus::not_predicted, 25, 20, diagonal(1, 1)));
    // S with its major axis along (1, 1): eigenvalues 4 and 1 rotated by 45° (image v down).
    const double c = std::sqrt(0.5);
    Mat2 R;
    R << c, -c, c, c;
    diag.features.push_back(predicted(5, FeatureStatus::low_innovation_inlier, 25, 30,
                                      R * diagonal(4.0, 1.0) * R.transpose()));
    diag.map_size = diag.features.size();
    step_.filter = diag;
    track_.add(step_);
  }

  cv::Mat render() const { return render_overlay(7, step_, frame_, track_, config_); }

  io::Frame frame_;
  OverlayConfig config_;
  pipeline::StepResult step_;
  RunTrack track_;
};

TEST_F(OverlayOfAHandMadeStep, EachStatusIsAPlusOfItsColourAtThePredictedPixel) {
  const cv::Mat canvas = render();
  ASSERT_EQ(canvas.type(), CV_8UC3);
  const struct {
    double u, v;
    cv::Scalar color;
  } expected[] = {{10, 10, kLowInnovationInlierColor},
                  {40, 10, kHighInnovationInlierColor},
                  {10, 30, kUnmatchedColor},
                  {40, 30, kOutlierColor}};
  for (const auto& e : expected) {
    const cv::Point c = at(e.u, e.v);
    EXPECT_EQ(canvas.at<cv::Vec3b>(c), bgr(e.color)) << e.u << "," << e.v;
    // The four arms of the '+' (4 canvas pixels each).
    EXPECT_EQ(canvas.at<cv::Vec3b>(c + cv::Point(4, 0)), bgr(e.color));
    EXPECT_EQ(canvas.at<cv::Vec3b>(c + cv::Point(-4, 0)), bgr(e.color));
    EXPECT_EQ(canvas.at<cv::Vec3b>(c + cv::Point(0, 4)), bgr(e.color));
    EXPECT_EQ(canvas.at<cv::Vec3b>(c + cv::Point(0, -4)), bgr(e.color));
    // Between the arms, inside the ellipse: the image.
    EXPECT_EQ(canvas.at<cv::Vec3b>(c + cv::Point(2, 2)), cv::Vec3b(kGrey, kGrey, kGrey));
  }
  // The feature that was not predicted is not drawn.
  EXPECT_EQ(canvas.at<cv::Vec3b>(at(25, 20)), cv::Vec3b(kGrey, kGrey, kGrey));
}

TEST_F(OverlayOfAHandMadeStep, TheSearchEllipseIsSAtTheChiSquareGate) {
  const cv::Mat canvas = render();
  const cv::Point c = at(10, 10);
  const int a = static_cast<int>(std::lround(std::sqrt(kGate * 4.0) * kScale));  // 18 px
  const int b = static_cast<int>(std::lround(std::sqrt(kGate * 1.0) * kScale));  // 9 px
  const cv::Scalar red = kLowInnovationInlierColor;
  EXPECT_TRUE(color_near(canvas, c + cv::Point(a, 0), red));
  EXPECT_TRUE(color_near(canvas, c + cv::Point(-a, 0), red));
  EXPECT_TRUE(color_near(canvas, c + cv::Point(0, b), red));
  EXPECT_TRUE(color_near(canvas, c + cv::Point(0, -b), red));
  // Nothing drawn where a circle of the major radius would pass along v, nor outside.
  EXPECT_FALSE(color_near(canvas, c + cv::Point(0, a), red));
  EXPECT_FALSE(color_near(canvas, c + cv::Point(a + 4, 0), red));

  // The rotated one: the major axis along (1, 1) in the image, the minor along (1, −1).
  const cv::Point r = at(25, 30);
  const int da = static_cast<int>(std::lround(std::sqrt(kGate * 4.0) * kScale * std::sqrt(0.5)));
  const int db = static_cast<int>(std::lround(std::sqrt(kGate * 1.0) * kScale * std::sqrt(0.5)));
  EXPECT_TRUE(color_near(canvas, r + cv::Point(da, da), red));
  EXPECT_TRUE(color_near(canvas, r + cv::Point(-da, -da), red));
  EXPECT_TRUE(color_near(canvas, r + cv::Point(db, -db), red));
  EXPECT_FALSE(color_near(canvas, r + cv::Point(da, -da), red));
}

TEST_F(OverlayOfAHandMadeStep, TheCanvasHasTheScaledImageAndAnEvenConstantSize) {
  const cv::Mat first = render();
  EXPECT_EQ(first.cols % 2, 0);
  EXPECT_EQ(first.rows % 2, 0);
  EXPECT_GE(first.rows, 40 * kScale);
  EXPECT_GT(first.cols, 60 * kScale);  // the image, then the trajectory panel
  // Another step of the same camera, with nothing in it: the same size.
  pipeline::StepResult empty;
  empty.T_world_cam.t = Vec3(1.0, 0.0, 1.0);
  track_.add(empty);
  EXPECT_EQ(render_overlay(8, empty, frame_, track_, config_).size(), first.size());
}

TEST_F(OverlayOfAHandMadeStep, TheTrajectoryPanelMarksResetsAndMapFeatures) {
  const cv::Mat without_reset = render();
  step_.filter->reset = true;
  step_.filter->reset_reason = "consistency";
  RunTrack with_reset;
  with_reset.add(step_);
  ASSERT_EQ(with_reset.resets().size(), 1u);
  const cv::Mat with_mark = render_overlay(7, step_, frame_, with_reset, config_);
  const cv::Rect panel(60 * kScale, 0, without_reset.cols - 60 * kScale, without_reset.rows);
  const auto count = [&](const cv::Mat& canvas, const cv::Scalar& color) {
    cv::Mat mask;
    cv::inRange(canvas(panel), color, color, mask);
    return cv::countNonZero(mask);
  };
  // The reset's circle and its "RESET" line are drawn in the reset colour.
  EXPECT_GT(count(with_mark, kResetColor), count(without_reset, kResetColor) + 20);
  // The six map features are red '+' (besides the legend's one).
  step_.filter->features.clear();
  const cv::Mat no_features = render_overlay(7, step_, frame_, track_, config_);
  EXPECT_GT(count(without_reset, kMapFeatureColor), count(no_features, kMapFeatureColor) + 6 * 5);
}

TEST(RunTrack, RecordsTheLoopsAcceptedBetweenItsSteps) {
  RunTrack track;
  pipeline::StepResult step;
  for (int k = 0; k < 5; ++k) {
    step.T_world_cam.t = Vec3(0.1 * k, 0.0, 0.0);
    step.loops_accepted.clear();
    if (k == 4) {
      step.loops_accepted = {0, 2, 9};  // 9: a step never added (it is left out)
    }
    track.add(step);
  }
  EXPECT_EQ(track.loops(), (std::vector<TrackLoop>{{0, 4}, {2, 4}}));
}

TEST_F(OverlayOfAHandMadeStep, AnAcceptedLoopIsAGreenLineAndALineOfText) {
  RunTrack track;
  pipeline::StepResult start = step_;
  start.T_world_cam.t = Vec3(0.0, 0.0, 0.0);
  track.add(start);
  pipeline::StepResult far = step_;
  far.T_world_cam.t = Vec3(2.0, 0.0, 2.0);
  track.add(far);
  pipeline::StepResult back = step_;
  back.T_world_cam.t = Vec3(0.2, 0.0, 0.1);
  const cv::Mat without_loop = [&] {
    RunTrack t = track;
    t.add(back);
    return render_overlay(9, back, frame_, t, config_);
  }();
  back.loops_accepted = {0};
  track.add(back);
  ASSERT_EQ(track.loops().size(), 1u);
  const cv::Mat with_loop = render_overlay(9, back, frame_, track, config_);
  const cv::Rect panel(60 * kScale, 0, with_loop.cols - 60 * kScale, with_loop.rows);
  const auto count = [&](const cv::Mat& canvas) {
    cv::Mat mask;
    cv::inRange(canvas(panel), kLoopColor, kLoopColor, mask);
    return cv::countNonZero(mask);
  };
  EXPECT_EQ(count(without_loop), 0);
  // The text, the legend's mark and the 2-px line between the first and the last position.
  EXPECT_GT(count(with_loop), 100);
  const cv::Rect text_line(panel.x, 3 * 20, panel.width, 20);  // the fourth line of figures
  cv::Mat text_mask;
  cv::inRange(with_loop(text_line), kLoopColor, kLoopColor, text_mask);
  EXPECT_GT(cv::countNonZero(text_mask), 20);
}

TEST(Overlay, VroDrawsItsInliersAndNoEllipses) {
  io::Frame frame = test::flat_frame(60, 40, 50.0, kGrey, 2.0f);
  pipeline::StepResult step;
  step.vro_inlier_pixels = {Vec2(20, 20), Vec2(30, 10)};
  RunTrack track;
  track.add(step);
  OverlayConfig config;
  config.image_scale = kScale;
  const cv::Mat canvas = render_overlay(0, step, frame, track, config);
  for (const Vec2& p : step.vro_inlier_pixels) {
    EXPECT_EQ(canvas.at<cv::Vec3b>(at(p.x(), p.y())), bgr(kMapFeatureColor));
  }
  EXPECT_EQ(canvas.at<cv::Vec3b>(at(20, 20) + cv::Point(8, 0)), cv::Vec3b(kGrey, kGrey, kGrey));
}

TEST(Overlay, AutoScaleMakesSmallImagesLegibleAndBadInputIsAnError) {
  io::Frame frame = test::flat_frame(176, 144, 220.0, kGrey, 2.0f);
  pipeline::StepResult step;
  RunTrack track;
  track.add(step);
  const cv::Mat canvas = render_overlay(0, step, frame, track, OverlayConfig{});
  EXPECT_EQ(canvas.rows, 144 * 3);  // 3× makes it at least 400 px high

  OverlayConfig bad;
  bad.gate_probability = 1.0;
  EXPECT_THROW(render_overlay(0, step, frame, track, bad), ConfigError);
  frame.intensity = cv::Mat();
  EXPECT_THROW(render_overlay(0, step, frame, track, OverlayConfig{}), InputError);
}

}  // namespace
}  // namespace ekfslam::viz
