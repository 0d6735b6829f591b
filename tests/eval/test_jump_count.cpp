// The jump count (eval/jump_count.hpp) on hand-made trajectories: a steady motion, and the
// same with one step made too long (translation) or too large a turn (rotation).

#include "ekfslam/eval/jump_count.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "ekfslam/core/error.hpp"
#include "ekfslam/core/quaternion.hpp"
#include "eval_fixtures.hpp"

namespace ekfslam::eval {
namespace {

using test::diagonal_covariance;
using test::make_pose;
using test::stamped;

// 20 poses 0.1 s apart: 10 cm forward and 0.02 rad about y per step. The estimate equals the
// truth, every pose with covariance diag(1 cm², (0.01 rad)²) (σ 1 cm and 0.01 rad: a jump
// is an excess over 5 cm or 0.05 rad).
struct Fixture {
  io::Trajectory gt, est;
  io::PoseCovariances covariances;
  explicit Fixture(double sigma_position_m = 0.01, double sigma_rotation_rad = 0.01) {
    for (int k = 0; k < 20; ++k) {
      const double t = 5.0 + 0.1 * k;
      gt.push_back(stamped(t, make_pose(Vec3(0.0, 0.0, 0.1 * k), Vec3(0.0, 0.02 * k, 0.0))));
      est.push_back(stamped(t + 0.001, gt.back().T_world_cam));
      covariances.push_back({t + 0.001, diagonal_covariance(sigma_position_m, sigma_rotation_rad)});
    }
  }
  /// Every estimated position from pose `from` on moved by `offset`: one step of its own
  /// length + |offset| (along the motion), the others as before.
  void shift_from(std::size_t from, const Vec3& offset) {
    for (std::size_t k = from; k < est.size(); ++k) {
      est[k].T_world_cam.t += offset;
    }
  }
  /// Every estimated orientation from pose `from` on turned by `angle` about y in its own
  /// frame: one step turns `angle` more than the truth, the others as much as it.
  void turn_from(std::size_t from, double angle) {
    for (std::size_t k = from; k < est.size(); ++k) {
      est[k].T_world_cam.q = core::quat_multiply(
          est[k].T_world_cam.q, core::quat_from_rotation_vector(Vec3(0.0, angle, 0.0)));
    }
  }
};

TEST(JumpCount, TheTruthHasNoJumps) {
  const Fixture f;
  const JumpCount j = count_jumps(f.gt, f.est, f.covariances);
  EXPECT_EQ(j.steps, 19u);
  EXPECT_EQ(j.jumps, 0u);
  EXPECT_EQ(j.translation_jumps, 0u);
  EXPECT_EQ(j.rotation_jumps, 0u);
  EXPECT_NEAR(j.max_translation_excess, 0.0, 1e-9);
  EXPECT_NEAR(j.max_rotation_excess, 0.0, 1e-6);
  EXPECT_EQ(j.sigmas, 5.0);
}

TEST(JumpCount, OneTooLongStepIsOneJump) {
  Fixture f;
  f.shift_from(10, Vec3(0.0, 0.0, 0.2));  // step 10: 30 cm instead of 10 (20 σ)
  const JumpCount j = count_jumps(f.gt, f.est, f.covariances);
  EXPECT_EQ(j.jumps, 1u);
  EXPECT_EQ(j.translation_jumps, 1u);
  EXPECT_EQ(j.rotation_jumps, 0u);
  EXPECT_NEAR(j.max_translation_excess, 20.0, 1e-6);
}

TEST(JumpCount, OneTooLargeTurnIsOneJump) {
  Fixture f;
  f.turn_from(7, 0.2);  // step 7: 0.22 rad instead of 0.02 (20 σ)
  const JumpCount j = count_jumps(f.gt, f.est, f.covariances);
  EXPECT_EQ(j.jumps, 1u);
  EXPECT_EQ(j.rotation_jumps, 1u);
  EXPECT_EQ(j.translation_jumps, 0u);
  EXPECT_NEAR(j.max_rotation_excess, 20.0, 1e-4);
}

TEST(JumpCount, AJumpWithinTheReportedUncertaintyIsNone) {
  Fixture f(0.1, 0.1);  // σ 10 cm: a 20 cm excess is 2 σ
  f.shift_from(10, Vec3(0.0, 0.0, 0.2));
  EXPECT_EQ(count_jumps(f.gt, f.est, f.covariances).jumps, 0u);
  // The threshold is the caller's: at 1 σ it is a jump.
  EXPECT_EQ(count_jumps(f.gt, f.est, f.covariances, 0.02, 1.0).jumps, 1u);
}

TEST(JumpCount, AStepShorterThanTheTruthIsNoJump) {
  Fixture f;
  f.shift_from(10, Vec3(0.0, 0.0, -0.1));  // step 10 does not move at all
  EXPECT_EQ(count_jumps(f.gt, f.est, f.covariances).jumps, 0u);
}

TEST(JumpCount, TheWorldFrameOfTheEstimateDoesNotMatter) {
  Fixture f;
  f.shift_from(10, Vec3(0.0, 0.0, 0.2));
  const io::Trajectory moved =
      test::transformed(make_pose(Vec3(3.0, -1.0, 2.0), Vec3(0.3, -0.5, 1.0)), f.est);
  EXPECT_EQ(count_jumps(f.gt, moved, f.covariances).jumps, 1u);
}

TEST(JumpCount, PosesWithoutCovarianceAreNotChecked) {
  Fixture f;
  f.shift_from(10, Vec3(0.0, 0.0, 0.2));
  f.covariances.erase(f.covariances.begin() + 10);
  const JumpCount j = count_jumps(f.gt, f.est, f.covariances);
  EXPECT_EQ(j.steps, 18u);
  EXPECT_EQ(j.jumps, 0u);
}

TEST(JumpCount, ACovarianceOfAnotherRunIsAnError) {
  Fixture f;
  f.covariances.push_back({99.0, diagonal_covariance(0.01, 0.01)});
  EXPECT_THROW((void)count_jumps(f.gt, f.est, f.covariances), InputError);
}

TEST(JumpCount, JsonNamesEveryField) {
  Fixture f;
  f.shift_from(10, Vec3(0.0, 0.0, 0.2));
  const nlohmann::json j = to_json(count_jumps(f.gt, f.est, f.covariances));
  EXPECT_EQ(j.at("jumps"), 1);
  EXPECT_EQ(j.at("steps"), 19);
  EXPECT_EQ(j.at("translation_jumps"), 1);
  EXPECT_EQ(j.at("rotation_jumps"), 0);
  EXPECT_EQ(j.at("sigmas"), 5.0);
  EXPECT_NEAR(j.at("max_translation_excess").get<double>(), 20.0, 1e-6);
}

}  // namespace
}  // namespace ekfslam::eval
