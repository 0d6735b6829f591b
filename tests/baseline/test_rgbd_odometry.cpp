#include "ekfslam/baseline/rgbd_odometry.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "support/box_room.hpp"
#include "ekfslam/core/error.hpp"
#include "ekfslam/core/quaternion.hpp"
#include "ekfslam/core/random.hpp"
#include "ekfslam/sim/wall_scene.hpp"

namespace ekfslam::baseline {
namespace {

constexpr RgbdOdometryKind kAllKinds[] = {RgbdOdometryKind::rgbd, RgbdOdometryKind::icp,
                                          RgbdOdometryKind::rgbd_icp, RgbdOdometryKind::fast_icp};

// The step from `first` to `second` measured by `kind`.
RgbdOdometryStep measure(RgbdOdometryKind kind, const io::Frame& first, const io::Frame& second) {
  RgbdFrameOdometry odometry(kind, BaselineConfig{}, BaselineInput{});
  EXPECT_EQ(odometry.process(first).status, RgbdOdometryStatus::first_frame);
  return odometry.process(second);
}

// How closely each baseline recovers a small motion of the box room. RgbdOdometry is
// photometric only and, with OpenCV's defaults, uses only the 7 % of pixels with the largest
// gradients (maxPointsPart): on this smooth synthetic texture it trades up to ~8 mm of
// translation for a fraction of a degree of rotation (the two move the image alike). The
// depth-based ones are near exact.
struct Tolerance {
  double translation_m;
  double rotation_rad;
};
Tolerance tolerance(RgbdOdometryKind kind) {
  constexpr double kDeg = std::numbers::pi / 180.0;
  return kind == RgbdOdometryKind::rgbd ? Tolerance{0.01, 0.3 * kDeg}
                                        : Tolerance{0.002, 0.05 * kDeg};
}

core::Pose translated(const Vec3& t) {
  core::Pose T;
  T.t = t;
  return T;
}

TEST(BaselineMethods, NamesRoundTrip) {
  EXPECT_EQ(baseline_method_names(),
            (std::vector<std::string>{"cv-rgbd", "cv-icp", "cv-rgbd-icp", "cv-fast-icp"}));
  for (const RgbdOdometryKind kind : kAllKinds) {
    EXPECT_EQ(parse_baseline_method(method_name(kind)), kind);
  }
  EXPECT_FALSE(parse_baseline_method("vro"));
  EXPECT_EQ(std::string(to_string(RgbdOdometryStatus::failed)), "baseline_failed");
}

TEST(BaselineMethods, BadConfigurationIsAConfigError) {
  BaselineConfig config;
  config.max_depth_m = 0.0;
  EXPECT_THROW(RgbdFrameOdometry(RgbdOdometryKind::rgbd, config, {}), ConfigError);
  config = {};
  config.max_rotation_deg = 200.0;
  EXPECT_THROW(RgbdFrameOdometry(RgbdOdometryKind::icp, config, {}), ConfigError);
}

// Moving camera k by `t` (in camera k−1's frame) must come out as T_prev_cur.t = t: the
// sign and the axis of our convention (x right, y down, z forward).
struct TranslationCase {
  RgbdOdometryKind kind;
  Vec3 t;
};

class BoxRoomTranslation : public ::testing::TestWithParam<TranslationCase> {};

TEST_P(BoxRoomTranslation, IsMeasuredAlongItsAxisWithItsLength) {
  const auto [kind, t] = GetParam();
  const camera::PinholeCamera camera(test::box_room_intrinsics());
  const io::Frame first = test::render_box_room(camera, core::Pose{});
  const io::Frame second = test::render_box_room(camera, translated(t));
  const RgbdOdometryStep step = measure(kind, first, second);
  ASSERT_EQ(step.status, RgbdOdometryStatus::ok) << method_name(kind);
  EXPECT_GT(step.depth_pixels, 70000u);
  const Vec3& estimated = step.T_prev_cur.t;
  // A sign flip would be off by twice the 3 cm step, a swapped axis by 1.4 times.
  EXPECT_LT((estimated - t).norm(), tolerance(kind).translation_m)
      << method_name(kind) << ": " << estimated.transpose();
  EXPECT_LT(core::rotation_angle_between(step.T_prev_cur.q, core::quat_identity()),
            tolerance(kind).rotation_rad)
      << method_name(kind);
}

std::vector<TranslationCase> translation_cases() {
  std::vector<TranslationCase> cases;
  for (const RgbdOdometryKind kind : kAllKinds) {
    for (const Vec3& t : {Vec3(0.03, 0.0, 0.0), Vec3(0.0, 0.03, 0.0), Vec3(0.0, 0.0, 0.03),
                          Vec3(-0.02, 0.01, -0.02)}) {
      cases.push_back({kind, t});
    }
  }
  return cases;
}

INSTANTIATE_TEST_SUITE_P(AllBaselines, BoxRoomTranslation,
                         ::testing::ValuesIn(translation_cases()));

TEST(BoxRoomRotation, APanToTheRightIsAPositiveRotationAboutY) {
  const camera::PinholeCamera camera(test::box_room_intrinsics());
  const io::Frame first = test::render_box_room(camera, core::Pose{});
  core::Pose panned;
  const Vec3 rotation(0.0, 2.0 * std::numbers::pi / 180.0, 0.0);  // 2° about y (down)
  panned.q = core::quat_from_rotation_vector(rotation);
  const io::Frame second = test::render_box_room(camera, panned);
  for (const RgbdOdometryKind kind : kAllKinds) {
    const RgbdOdometryStep step = measure(kind, first, second);
    ASSERT_EQ(step.status, RgbdOdometryStatus::ok) << method_name(kind);
    EXPECT_LT((core::rotation_vector(step.T_prev_cur.q) - rotation).norm(),
              tolerance(kind).rotation_rad)
        << method_name(kind) << ": " << core::rotation_vector(step.T_prev_cur.q).transpose();
    EXPECT_LT(step.T_prev_cur.t.norm(), tolerance(kind).translation_m)
        << method_name(kind) << ": " << step.T_prev_cur.t.transpose();
  }
}

// The ToF path: radial range converted to z, 16-bit amplitude stretched. A single wall
// constrains depth-only ICP along the optical axis only, so that is the axis tested.
TEST(ToFWall, ApproachingTheWallIsMeasured) {
  const camera::PinholeCamera camera(sim::sr4000_nominal_intrinsics());
  core::RandomSource rng(3);
  const sim::WallScene wall(rng);
  const Vec3 t(0.0, 0.0, 0.04);
  const io::Frame first = wall.render(camera, core::Pose{}, 0.0, rng);
  const io::Frame second = wall.render(camera, translated(t), 0.1, rng);
  for (const RgbdOdometryKind kind :
       {RgbdOdometryKind::rgbd, RgbdOdometryKind::icp, RgbdOdometryKind::rgbd_icp}) {
    const RgbdOdometryStep step = measure(kind, first, second);
    ASSERT_EQ(step.status, RgbdOdometryStatus::ok) << method_name(kind);
    EXPECT_NEAR(step.T_prev_cur.t.z(), t.z(), 0.003) << method_name(kind);
  }
  // FastICPOdometry refuses the plane (its 6×6 normal equations are singular along the
  // wall): a flagged failure with zero motion, not a guess.
  const RgbdOdometryStep fast = measure(RgbdOdometryKind::fast_icp, first, second);
  EXPECT_EQ(fast.status, RgbdOdometryStatus::failed);
  EXPECT_EQ(fast.T_prev_cur.t, Vec3::Zero());
}

TEST(FailurePath, ABlankFrameIsAFlaggedZeroMotionStep) {
  const camera::PinholeCamera camera(test::box_room_intrinsics());
  const io::Frame first = test::render_box_room(camera, core::Pose{});
  io::Frame blank = test::render_box_room(camera, translated(Vec3(0.01, 0.0, 0.0)));
  blank.range.setTo(cv::Scalar(0.0f));
  for (const RgbdOdometryKind kind : kAllKinds) {
    const RgbdOdometryStep step = measure(kind, first, blank);
    EXPECT_EQ(step.status, RgbdOdometryStatus::failed) << method_name(kind);
    EXPECT_EQ(step.depth_pixels, 0u);
    EXPECT_EQ(step.T_prev_cur.t, Vec3::Zero()) << method_name(kind);
    EXPECT_EQ(step.T_prev_cur.q, core::quat_identity()) << method_name(kind);
  }
}

TEST(FailurePath, AMotionBeyondTheLimitFails) {
  const camera::PinholeCamera camera(test::box_room_intrinsics());
  const io::Frame first = test::render_box_room(camera, core::Pose{});
  const io::Frame second = test::render_box_room(camera, translated(Vec3(0.0, 0.0, 0.03)));
  BaselineConfig config;
  config.max_translation_m = 0.01;  // the 3 cm step is over the limit
  RgbdFrameOdometry odometry(RgbdOdometryKind::rgbd_icp, config, {});
  odometry.process(first);
  EXPECT_EQ(odometry.process(second).status, RgbdOdometryStatus::failed);
}

}  // namespace
}  // namespace ekfslam::baseline
