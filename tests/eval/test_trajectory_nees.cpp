// The NEES of a run's poses (eval/trajectory_nees.hpp) on hand-made trajectories whose
// errors and covariances give known values.

#include "ekfslam/eval/trajectory_nees.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "ekfslam/core/error.hpp"
#include "eval_fixtures.hpp"

namespace ekfslam::eval {
namespace {

using test::diagonal_covariance;
using test::make_pose;
using test::stamped;

// Four poses; the estimate is off by (k cm in x, 0.01·k rad about z) at pose k, and every
// covariance is diag(1 cm², 0.01² rad²): position NEES k², rotation NEES k², pose NEES 2k².
struct Fixture {
  io::Trajectory gt, est;
  io::PoseCovariances covariances;
  Fixture() {
    for (int k = 0; k < 4; ++k) {
      const double t = 10.0 + 0.1 * k;
      const core::Pose truth = make_pose(Vec3(0.3 * k, 0.0, 1.0), Vec3(0.0, 0.2 * k, 0.0));
      gt.push_back(stamped(t, truth));
      // truth = estimate ⊕ (δr, δθ): δr = (k cm, 0, 0) in the world, δθ = (0, 0, 0.01·k)
      // in the estimated camera frame.
      core::Pose estimate = core::compose(truth, make_pose(Vec3::Zero(), Vec3(0, 0, -0.01 * k)));
      estimate.t = truth.t - Vec3(0.01 * k, 0.0, 0.0);
      est.push_back(stamped(t + 0.001, estimate));
      covariances.push_back({t + 0.001, diagonal_covariance(0.01, 0.01)});
    }
  }
};

TEST(TrajectoryNees, KnownErrorsGiveTheirMahalanobisDistances) {
  const Fixture f;
  const TrajectoryNees n = evaluate_nees(f.gt, f.est, f.covariances);
  EXPECT_EQ(n.poses, 4u);
  EXPECT_EQ(n.skipped, 0u);
  // Position and rotation NEES 0, 1, 4, 9; the pose NEES their sum.
  EXPECT_NEAR(n.position.mean, 14.0 / 4.0, 1e-9);
  EXPECT_NEAR(n.position.median, 2.5, 1e-9);
  EXPECT_NEAR(n.rotation.mean, 14.0 / 4.0, 1e-6);
  EXPECT_NEAR(n.pose.mean, 7.0, 1e-6);
  EXPECT_NEAR(n.pose.median, 5.0, 1e-6);
  // χ²₃ 95 % two-sided: [0.2158, 9.3484]: 1 and 4 inside, 0 below, 9 inside.
  EXPECT_NEAR(n.position.lower, 0.2158, 1e-4);
  EXPECT_NEAR(n.position.upper, 9.3484, 1e-4);
  EXPECT_DOUBLE_EQ(n.position.inside_fraction, 0.75);
  // χ²₆: [1.2373, 14.4494]: 0 below, 2, 8 inside, 18 above.
  EXPECT_DOUBLE_EQ(n.pose.inside_fraction, 0.5);
  EXPECT_EQ(n.pose.dof, 6.0);
}

TEST(TrajectoryNees, PosesWithoutACovarianceDoNotCountAndSingularOnesAreSkipped) {
  Fixture f;
  f.covariances.erase(f.covariances.begin() + 3);  // pose 3: no covariance
  f.covariances[0].covariance.setZero();           // pose 0: exact (not positive definite)
  const TrajectoryNees n = evaluate_nees(f.gt, f.est, f.covariances);
  EXPECT_EQ(n.poses, 2u);
  EXPECT_EQ(n.skipped, 1u);
  EXPECT_NEAR(n.position.mean, 2.5, 1e-9);  // poses 1 and 2
  const nlohmann::json j = to_json(n);
  EXPECT_EQ(j["poses"], 2);
  EXPECT_EQ(j["skipped"], 1);
  EXPECT_NEAR(j["pose"]["mean"].get<double>(), n.pose.mean, 1e-12);
  EXPECT_TRUE(j["rotation"].contains("inside_fraction"));
}

TEST(TrajectoryNees, NoCovarianceGivesNullFigures) {
  const Fixture f;
  const TrajectoryNees n = evaluate_nees(f.gt, f.est, {});
  EXPECT_EQ(n.poses, 0u);
  EXPECT_TRUE(std::isnan(n.pose.mean));
  EXPECT_TRUE(to_json(n)["pose"]["mean"].is_null());
}

TEST(TrajectoryNees, ACovarianceOfAnotherRunIsAnInputError) {
  Fixture f;
  f.covariances[1].timestamp += 0.05;
  try {
    evaluate_nees(f.gt, f.est, f.covariances);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no pose in the estimated trajectory"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace ekfslam::eval
