#include <gtest/gtest.h>

#include <cmath>

#include "ekfslam/core/error.hpp"
#include "ekfslam/eval/endpoint_error.hpp"
#include "eval_fixtures.hpp"

namespace ekfslam::eval {
namespace {

using test::make_pose;
using test::stamped;

// A 1 m square loop in the xy plane, back at the start: path length 4 m.
io::Trajectory square_loop() {
  return {stamped(0, make_pose({0, 0, 0})), stamped(1, make_pose({1, 0, 0})),
          stamped(2, make_pose({1, 1, 0})), stamped(3, make_pose({0, 1, 0})),
          stamped(4, make_pose({0, 0, 0}))};
}

TEST(EndpointError, KnownEndpointErrorOverTheGroundTruthLength) {
  const io::Trajectory gt = square_loop();
  io::Trajectory est = gt;
  est.back().T_world_cam.t = Vec3(0.06, 0.08, 0.0);  // 0.1 m off at the end
  const EndpointError e = compute_endpoint_error(gt, est, associate(gt, est));
  EXPECT_NEAR(e.error_m, 0.1, 1e-12);
  EXPECT_NEAR(e.length_m, 4.0, 1e-12);
  EXPECT_NEAR(e.epen_pct, 2.5, 1e-10);
}

TEST(EndpointError, EstimateStartingElsewhereIsMovedToTheGroundTruthStart) {
  const io::Trajectory gt = square_loop();
  io::Trajectory est = gt;
  est.back().T_world_cam.t = Vec3(0.06, 0.08, 0.0);
  est = test::transformed(make_pose({5, -3, 2}, {0.2, 0.4, -1.0}), est);
  const EndpointError e = compute_endpoint_error(gt, est, associate(gt, est));
  EXPECT_NEAR(e.error_m, 0.1, 1e-12);
  EXPECT_NEAR(e.epen_pct, 2.5, 1e-10);
}

TEST(EndpointError, HeadingErrorAfterTheStartCounts) {
  // Both start at the origin; the estimate turns left at 1 m and ends at (1, 1, 0) instead
  // of (2, 0, 0): error √2 m over a 2 m path.
  io::Trajectory gt = {stamped(0, make_pose({0, 0, 0})), stamped(1, make_pose({1, 0, 0})),
                       stamped(2, make_pose({2, 0, 0}))};
  io::Trajectory est = {stamped(0, make_pose({0, 0, 0})), stamped(1, make_pose({1, 0, 0})),
                        stamped(2, make_pose({1, 1, 0}))};
  const EndpointError e = compute_endpoint_error(gt, est, associate(gt, est));
  EXPECT_NEAR(e.error_m, std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(e.length_m, 2.0, 1e-12);
  EXPECT_NEAR(e.epen_pct, 100.0 * std::sqrt(2.0) / 2.0, 1e-10);
}

TEST(EndpointError, LengthCoversOnlyTheAssociatedTimeSpan) {
  io::Trajectory gt = square_loop();
  gt.push_back(stamped(5, make_pose({0, 0, 10})));             // after the estimate ends
  gt.insert(gt.begin(), stamped(-1, make_pose({0, 0, -10})));  // before it starts
  io::Trajectory est = square_loop();
  const EndpointError e = compute_endpoint_error(gt, est, associate(gt, est));
  EXPECT_NEAR(e.error_m, 0.0, 1e-12);
  EXPECT_NEAR(e.length_m, 4.0, 1e-12);
}

TEST(LoopClosureError, PaperDefinitionWithTheEstimateLength) {
  io::Trajectory est = square_loop();
  est.back().T_world_cam.t = Vec3(0.1, 0.0, 0.0);
  const EndpointError e = compute_loop_closure_error(est);
  const double length = 3.0 + std::sqrt(0.01 + 1.0);
  EXPECT_NEAR(e.error_m, 0.1, 1e-12);
  EXPECT_NEAR(e.length_m, length, 1e-12);
  EXPECT_NEAR(e.epen_pct, 10.0 / length, 1e-10);
}

TEST(LoopClosureError, UndefinedOverZeroLengthAndTooShort) {
  const io::Trajectory still = {stamped(0, make_pose({1, 2, 3})), stamped(1, make_pose({1, 2, 3}))};
  EXPECT_TRUE(std::isnan(compute_loop_closure_error(still).epen_pct));
  EXPECT_THROW(compute_loop_closure_error({still.front()}), InputError);
}

}  // namespace
}  // namespace ekfslam::eval
