// The iterated (Gauss–Newton) EKF update, UpdateConfig::max_iterations > 1
// (docs/filter_math.md, "Iterated update"): one iteration is the EKF update bit for bit; on a
// strongly nonlinear case the iterated mean is a stationary point of the MAP cost and the
// steps shrink; the iteration count and the early stop; failures leave the state unchanged.

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/QR>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <vector>

#include "ekfslam/filter/block_update.hpp"
#include "ekfslam/filter/ekf_update.hpp"
#include "ekfslam/filter/observation_model.hpp"
#include "filter_fixtures.hpp"
#include "support/numerical_jacobian.hpp"

namespace ekfslam::filter {
namespace {

constexpr int kSamples = 5;

/// The single-linearization update as it was before the iterated one, from the block
/// products: ν = z − h(x), M = P Hᵀ, S = H M + σ² I, then joseph_update(). max_iterations 1
/// must give exactly this.
bool reference_ekf_update(EkfState& state, const std::vector<Observation>& observations,
                          const camera::PinholeCamera& camera, double sigma_px) {
  std::vector<ObservationBlock<2>> blocks(observations.size());
  VecX nu(2 * static_cast<Eigen::Index>(observations.size()));
  for (std::size_t j = 0; j < observations.size(); ++j) {
    ObservationBlock<2>& b = blocks[j];
    b.column = feature_offset(observations[j].feature);
    const std::optional<Vec2> h = observe_feature(
        camera, state.T_world_cam(), state.x.segment<3>(b.column), &b.H_pose, &b.H_feature);
    if (!h) {
      return false;
    }
    nu.segment<2>(2 * static_cast<Eigen::Index>(j)) = observations[j].pixel - *h;
  }
  const MatX PHt = times_H_transpose<2>(state.P, blocks);
  MatX S = H_times<2>(blocks, PHt);
  S.diagonal().array() += sigma_px * sigma_px;
  const Eigen::LLT<MatX> S_llt(S);
  const VecX R_diagonal = VecX::Constant(nu.size(), sigma_px * sigma_px);
  return joseph_update<2>(state, blocks, nu, R_diagonal, PHt, S_llt);
}

/// Observations of the given features: their predicted pixels plus noise of σ `noise_px`.
std::vector<Observation> noisy_observations(const EkfState& state,
                                            const std::vector<std::size_t>& features,
                                            const camera::PinholeCamera& camera,
                                            core::RandomSource& rng, double noise_px) {
  std::vector<Observation> observations;
  for (const std::size_t i : features) {
    const Vec2 h = *observe_feature(camera, state.T_world_cam(), state.p_world_feature(i));
    observations.push_back({i, h + Vec2(rng.normal(0.0, noise_px), rng.normal(0.0, noise_px))});
  }
  return observations;
}

VecX normal_vector(core::RandomSource& rng, Eigen::Index n) {
  VecX v(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    v[i] = rng.normal();
  }
  return v;
}

bool same_bits(const EkfState& a, const EkfState& b) {
  return a.x.size() == b.x.size() && a.P.rows() == b.P.rows() && a.P.cols() == b.P.cols() &&
         std::memcmp(a.x.data(), b.x.data(), sizeof(double) * a.x.size()) == 0 &&
         std::memcmp(a.P.data(), b.P.data(), sizeof(double) * a.P.size()) == 0;
}

UpdateConfig iterated(std::size_t max_iterations, double step_tolerance) {
  UpdateConfig c;
  c.max_iterations = max_iterations;
  c.step_tolerance = step_tolerance;
  return c;
}

// 1. One iteration is today's update, bit for bit, world-frame and robocentric.

TEST(IteratedUpdate, OneIterationIsTheEkfUpdateBitForBit) {
  const camera::PinholeCamera camera = test::sr4000_camera();
  core::RandomSource rng(401);
  for (int s = 0; s < kSamples; ++s) {
    for (const bool robocentric : {false, true}) {
      const EkfState prior =
          robocentric ? test::random_robocentric_state(rng, 8) : test::random_state(rng, 8);
      const std::vector<Observation> observations =
          noisy_observations(prior, {6, 1, 3, 0, 7}, camera, rng, 3.0);
      EkfState expected = prior;
      ASSERT_TRUE(reference_ekf_update(expected, observations, camera, 1.3));
      for (const double tolerance : {0.0, 1e-3, 1e9}) {
        EkfState state = prior;
        UpdateConfig config = iterated(1, tolerance);
        config.pixel_sigma_px = 1.3;
        const UpdateResult result = update(state, observations, camera, config);
        ASSERT_TRUE(result.ok());
        EXPECT_EQ(result.iterations, 1u);
        EXPECT_EQ(result.stop, IterationStop::max_iterations);
        EXPECT_TRUE(same_bits(state, expected)) << "robocentric " << robocentric;
      }
      // The default configuration is one iteration.
      EkfState state = prior;
      UpdateConfig defaults;
      defaults.pixel_sigma_px = 1.3;
      ASSERT_TRUE(update(state, observations, camera, defaults).ok());
      EXPECT_TRUE(same_bits(state, expected));
      // More iterations that stop at the first step (a tolerance above it) go through the
      // iteration and still give the EKF update exactly.
      state = prior;
      UpdateConfig stops_at_once = iterated(5, 1e9);
      stops_at_once.pixel_sigma_px = 1.3;
      const UpdateResult result = update(state, observations, camera, stops_at_once);
      ASSERT_TRUE(result.ok());
      EXPECT_EQ(result.iterations, 1u);
      EXPECT_EQ(result.stop, IterationStop::converged);
      EXPECT_GT(result.last_step, 0.0);
      EXPECT_TRUE(same_bits(state, expected));
      // and a second iteration does change the result (the reference is not the only fixed
      // point of this test).
      state = prior;
      UpdateConfig two = iterated(2, 0.0);
      two.pixel_sigma_px = 1.3;
      ASSERT_TRUE(update(state, observations, camera, two).ok());
      EXPECT_FALSE(same_bits(state, expected));
    }
  }
}

// 2. A strongly nonlinear case: close features, a large pose uncertainty, a big innovation.

/// Its prior: P = T Σ Tᵀ with Σ a dense positive-definite covariance of the minimal
/// coordinates a = [δr; δθ; δf_1 …; (δr_o; δθ_o)] and T = ∂x/∂a (I on positions, ½ L(q̂)[0; I]
/// on each quaternion), so P's null space is exactly the quaternions' norm directions, as
/// after normalize_quaternion(). The MAP cost is a function of a: x = x_0 + T a.
struct NonlinearCase {
  EkfState prior;
  MatX T;      ///< n × r
  MatX Sigma;  ///< r × r
  std::vector<Observation> observations;
  double sigma_px = 1.0;
};

NonlinearCase make_nonlinear_case(core::RandomSource& rng, bool robocentric) {
  NonlinearCase c;
  const std::size_t m = 4;
  const core::Pose T_world_cam = test::random_pose(rng);
  EkfState& state = c.prior;
  state.x.resize(feature_offset(m) + (robocentric ? kOriginSize : 0));
  state.x.head<kPoseSize>() = to_vector(T_world_cam);
  for (std::size_t i = 0; i < m; ++i) {  // 0.3–0.5 m in front of the camera
    const double z = rng.uniform(0.3, 0.5);
    state.x.segment<3>(feature_offset(i)) =
        T_world_cam.transform(Vec3(rng.uniform(-0.2, 0.2) * z, rng.uniform(-0.15, 0.15) * z, z));
    state.features.push_back(FeatureInfo{});
  }
  const Eigen::Index r = 6 + 3 * static_cast<Eigen::Index>(m) + (robocentric ? 6 : 0);
  c.T = MatX::Zero(state.x.size(), r);
  c.T.topLeftCorner<3, 3>().setIdentity();
  c.T.block<4, 3>(kQuatOffset, 3) =
      test::quat_perturbation_jacobian(state.x.segment<4>(kQuatOffset));
  c.T.block(kPoseSize, 6, 3 * m, 3 * m).setIdentity();
  if (robocentric) {
    state.has_origin = true;
    state.x.tail<kOriginSize>() = to_vector(test::random_pose(rng));
    const Eigen::Index o = state.origin_offset();
    c.T.block<3, 3>(o, r - 6).setIdentity();
    c.T.block<4, 3>(o + 3, r - 3) = test::quat_perturbation_jacobian(state.x.segment<4>(o + 3));
  }
  // σ: 4 cm and 0.08 rad on the pose, 2 cm on the features (and 5 cm, 0.05 rad on the
  // origin), correlated.
  VecX sigma(r);
  sigma.head<3>().setConstant(0.04);
  sigma.segment<3>(3).setConstant(0.08);
  sigma.segment(6, 3 * m).setConstant(0.02);
  if (robocentric) {
    sigma.segment<3>(r - 6).setConstant(0.05);
    sigma.tail<3>().setConstant(0.05);
  }
  MatX C = MatX::Identity(r, r);  // a random correlation matrix
  {
    MatX A(r, r);
    for (Eigen::Index j = 0; j < r; ++j) {
      A.col(j) = normal_vector(rng, r);
    }
    MatX W = A * A.transpose() + static_cast<double>(r) * MatX::Identity(r, r);
    const VecX d = W.diagonal().cwiseSqrt().cwiseInverse();
    C = d.asDiagonal() * W * d.asDiagonal();
  }
  c.Sigma = sigma.asDiagonal() * C * sigma.asDiagonal();
  c.Sigma = (0.5 * (c.Sigma + c.Sigma.transpose())).eval();
  state.P = c.T * c.Sigma * c.T.transpose();
  state.P = (0.5 * (state.P + state.P.transpose())).eval();
  // The truth: a 2.5σ draw from the prior; the observations from it with 1 px noise.
  const MatX L = Eigen::LLT<MatX>(c.Sigma).matrixL();
  const VecX a_true = 2.5 * L * normal_vector(rng, r);
  EkfState truth = state;
  truth.x += c.T * a_true;
  for (std::size_t i = 0; i < m; ++i) {
    const std::optional<Vec2> z =
        observe_feature(test::sr4000_camera(false), truth.T_world_cam(), truth.p_world_feature(i));
    if (z) {
      c.observations.push_back({i, *z + Vec2(rng.normal(), rng.normal())});
    }
  }
  return c;
}

/// x with every quaternion q replaced by q / (q · q̂_0), q̂_0 the prior's: the point of the
/// prior's affine subspace x_0 + range(P) with the same observations (h is invariant to the
/// scale of q), whose minimal coordinates are then a = T⁺ (that − x_0).
VecX minimal_coordinates(const NonlinearCase& c, const VecX& x) {
  VecX y = x;
  std::vector<Eigen::Index> quaternions = {kQuatOffset};
  if (c.prior.has_origin) {
    quaternions.push_back(c.prior.origin_offset() + 3);
  }
  for (const Eigen::Index o : quaternions) {
    const Vec4 q0 = c.prior.x.segment<4>(o).normalized();
    y.segment<4>(o) /= y.segment<4>(o).dot(q0);
  }
  return c.T.colPivHouseholderQr().solve(y - c.prior.x);
}

/// J(a) = aᵀ Σ⁻¹ a + |z − h(x_0 + T a)|² / σ²: the MAP cost the iteration minimizes.
double map_cost(const NonlinearCase& c, const VecX& a) {
  const camera::PinholeCamera camera = test::sr4000_camera(false);
  const VecX x = c.prior.x + c.T * a;
  double cost = a.dot(Eigen::LLT<MatX>(c.Sigma).solve(a));
  for (const Observation& obs : c.observations) {
    const std::optional<Vec2> h = observe_feature(camera, pose_of(x), feature_of(x, obs.feature));
    if (!h) {
      return std::numeric_limits<double>::infinity();
    }
    cost += (obs.pixel - *h).squaredNorm() / (c.sigma_px * c.sigma_px);
  }
  return cost;
}

VecX cost_gradient(const NonlinearCase& c, const VecX& a) {
  return ekfslam::test::numerical_jacobian(
             [&](const Eigen::VectorXd& v) { return Eigen::VectorXd::Constant(1, map_cost(c, v)); },
             a, 1e-7)
      .transpose();
}

TEST(IteratedUpdate, ConvergesToAStationaryPointOfTheMapCost) {
  const camera::PinholeCamera camera = test::sr4000_camera(false);
  core::RandomSource rng(402);
  for (int s = 0; s < kSamples; ++s) {
    for (const bool robocentric : {false, true}) {
      const NonlinearCase c = make_nonlinear_case(rng, robocentric);
      ASSERT_GE(c.observations.size(), 3u);
      EkfState ekf = c.prior;
      ASSERT_TRUE(update(ekf, c.observations, camera, UpdateConfig{}).ok());
      EkfState iekf = c.prior;
      const UpdateResult result = update(iekf, c.observations, camera, iterated(100, 1e-10));
      ASSERT_TRUE(result.ok());
      EXPECT_EQ(result.stop, IterationStop::converged);

      const VecX a_ekf = minimal_coordinates(c, ekf.x);
      const VecX a_iekf = minimal_coordinates(c, iekf.x);
      // The representation is exact: x_0 + T a has the iterate's observations.
      const VecX x_back = c.prior.x + c.T * a_iekf;
      EXPECT_LT((observe_feature(camera, pose_of(x_back), feature_of(x_back, 0)).value() -
                 observe_feature(camera, iekf.T_world_cam(), iekf.p_world_feature(0)).value())
                    .norm(),
                1e-9);
      const double g_ekf = cost_gradient(c, a_ekf).norm();
      const double g_iekf = cost_gradient(c, a_iekf).norm();
      // The case is nonlinear: the one-step EKF mean is far from stationary (|∇J| 1e4–1e6
      // here) ...
      EXPECT_GT(g_ekf, 1e3) << "sample " << s << " robocentric " << robocentric;
      // ... the iterated one is stationary up to the differences' own error (≈ 1e-6; the
      // iterates renormalized after every step would stop at |∇J| ≈ 0.005–1, off the
      // prior's subspace: docs/filter_math.md),
      EXPECT_LT(g_iekf, 1e-4) << "sample " << s << " robocentric " << robocentric;
      // and lower.
      EXPECT_LT(map_cost(c, a_iekf), map_cost(c, a_ekf));
      // Further iterations do not move it.
      EkfState more = c.prior;
      ASSERT_TRUE(update(more, c.observations, camera, iterated(200, 0.0)).ok());
      EXPECT_LT((more.x - iekf.x).cwiseAbs().maxCoeff(), 1e-9);
    }
  }
}

TEST(IteratedUpdate, TheStepsShrink) {
  // Gauss–Newton with residuals this large converges linearly (by a factor ≈ 0.3 per
  // iteration here) and may raise the cost on its first steps; the steps shrink throughout.
  const camera::PinholeCamera camera = test::sr4000_camera(false);
  core::RandomSource rng(403);
  for (int s = 0; s < kSamples; ++s) {
    const NonlinearCase c = make_nonlinear_case(rng, s % 2 == 1);
    std::vector<double> steps;
    for (std::size_t n = 1; n <= 20; ++n) {
      EkfState state = c.prior;
      // With max_iterations n the reported step is the n-th: x_n − x_{n−1}.
      const UpdateResult result = update(state, c.observations, camera, iterated(n, 0.0));
      ASSERT_TRUE(result.ok());
      ASSERT_EQ(result.iterations, n);
      EXPECT_EQ(result.stop, IterationStop::max_iterations);
      if (n > 1) {
        steps.push_back(result.last_step);
      }
    }
    for (std::size_t i = 1; i < steps.size(); ++i) {
      EXPECT_LT(steps[i], steps[i - 1]) << "sample " << s << " step " << i;
    }
    EXPECT_GT(steps.front(), 1.0);  // the relinearization moves the mean by over a prior σ
    EXPECT_LT(steps.back(), 1e-5 * steps.front());
  }
}

// 3. The iteration count and the early stop.

TEST(IteratedUpdate, UsesExactlyMaxIterationsWithoutATolerance) {
  const camera::PinholeCamera camera = test::sr4000_camera(false);
  core::RandomSource rng(404);
  const NonlinearCase c = make_nonlinear_case(rng, false);
  EkfState previous = c.prior;
  for (std::size_t n = 1; n <= 4; ++n) {
    EkfState state = c.prior;
    const UpdateResult result = update(state, c.observations, camera, iterated(n, 0.0));
    ASSERT_TRUE(result.ok());
    EXPECT_EQ(result.iterations, n);
    EXPECT_FALSE(same_bits(state, previous)) << n;  // each iteration changes the result
    previous = state;
  }
}

TEST(IteratedUpdate, TheToleranceStopsEarlyOnANearlyLinearCase) {
  const camera::PinholeCamera camera = test::sr4000_camera();
  core::RandomSource rng(405);
  for (int s = 0; s < kSamples; ++s) {
    // Features 1–6 m away, a few cm of uncertainty, 0.5 px of noise: nearly linear.
    EkfState prior = test::random_state(rng, 8);
    prior.P *= 0.1;
    const std::vector<Observation> observations =
        noisy_observations(prior, {0, 2, 3, 5, 7}, camera, rng, 0.5);
    EkfState state = prior;
    const UpdateResult result = update(state, observations, camera, iterated(20, 1e-3));
    ASSERT_TRUE(result.ok());
    EXPECT_EQ(result.stop, IterationStop::converged);
    EXPECT_GE(result.iterations, 2u);
    EXPECT_LE(result.iterations, 3u);
    EXPECT_LE(result.last_step, 1e-3);
    // An early stop after i iterations is exactly the result of max_iterations = i.
    EkfState fixed = prior;
    const UpdateResult fixed_result =
        update(fixed, observations, camera, iterated(result.iterations, 0.0));
    ASSERT_TRUE(fixed_result.ok());
    EXPECT_EQ(fixed_result.stop, IterationStop::max_iterations);
    EXPECT_TRUE(same_bits(state, fixed));
    // The step before the stop was above the tolerance (the first one, x_1 − x_0, was: the
    // iteration went on).
    if (result.iterations > 2) {
      EkfState before = prior;
      EXPECT_GT(
          update(before, observations, camera, iterated(result.iterations - 1, 0.0)).last_step,
          1e-3);
    }
  }
}

TEST(IteratedUpdate, ZeroIterationsIsACallerBug) {
  const camera::PinholeCamera camera = test::sr4000_camera();
  core::RandomSource rng(406);
  EkfState state = test::random_state(rng, 3);
  const std::vector<Observation> observations = noisy_observations(state, {0}, camera, rng, 1.0);
  EXPECT_THROW(update(state, observations, camera, iterated(0, 1e-3)), std::invalid_argument);
}

// 4. Failures.

TEST(IteratedUpdate, FailuresAtThePriorLeaveTheStateUnchanged) {
  const camera::PinholeCamera camera = test::sr4000_camera();
  core::RandomSource rng(407);
  const UpdateConfig config = iterated(5, 0.0);
  {
    EkfState state = test::random_state(rng, 4);
    const std::vector<Observation> observations =
        noisy_observations(state, {0, 1, 3}, camera, rng, 3.0);
    state.x.segment<3>(feature_offset(1)) = state.T_world_cam().transform(Vec3(0.1, 0.0, -2.0));
    const EkfState before = state;
    const UpdateResult result = update(state, observations, camera, config);
    EXPECT_EQ(result.status, UpdateStatus::not_projectable);
    EXPECT_EQ(result.observation, 1u);
    EXPECT_EQ(result.iterations, 0u);
    EXPECT_TRUE(same_bits(state, before));
  }
  {
    EkfState state = test::random_state(rng, 4);
    const std::vector<Observation> observations =
        noisy_observations(state, {2, 3}, camera, rng, 3.0);
    state.P.block<3, 3>(feature_offset(2), feature_offset(2)) = -10.0 * Mat3::Identity();
    const EkfState before = state;
    EXPECT_EQ(update(state, observations, camera, config).status,
              UpdateStatus::innovation_not_positive_definite);
    EXPECT_TRUE(same_bits(state, before));
  }
}

TEST(IteratedUpdate, ANonFiniteIterateLeavesTheStateUnchanged) {
  const camera::PinholeCamera camera = test::sr4000_camera();
  core::RandomSource rng(408);
  EkfState state = test::random_state(rng, 4);
  const std::vector<Observation> observations = noisy_observations(state, {0, 1}, camera, rng, 3.0);
  const Eigen::Index c = feature_offset(3);  // an unobserved feature's cross-covariance
  state.P(c, 0) = state.P(0, c) = std::numeric_limits<double>::quiet_NaN();
  const VecX x_before = state.x;
  const MatX P_before = state.P;
  EXPECT_EQ(update(state, observations, camera, iterated(4, 0.0)).status, UpdateStatus::non_finite);
  EXPECT_EQ(std::memcmp(state.x.data(), x_before.data(), sizeof(double) * x_before.size()), 0);
  EXPECT_EQ(std::memcmp(state.P.data(), P_before.data(), sizeof(double) * P_before.size()), 0);
}

TEST(IteratedUpdate, AnIterateThatDoesNotProjectEndsTheIteration) {
  // One feature 0.3 m ahead whose depth is uncertain (1 m) and strongly correlated with its x:
  // an observation 80 px to the left pulls it 2 m back, behind the camera. The EKF update
  // takes that step (it does not check its result); the iteration cannot linearize there and
  // applies the update of the last iterate it could, the prior: the EKF update again.
  const camera::PinholeCamera camera = test::sr4000_camera(false);
  EkfState prior = make_initial_state(core::Pose{}, 1e-8 * Mat7::Identity());
  prior.x.conservativeResize(feature_offset(1));
  prior.x.tail<3>() = Vec3(0.0, 0.0, 0.3);
  prior.features.push_back(FeatureInfo{});
  prior.P = MatX::Zero(feature_offset(1), feature_offset(1));
  prior.P.topLeftCorner<kPoseSize, kPoseSize>() = 1e-8 * Mat7::Identity();
  const double sx = 0.05;
  const double sz = 1.0;
  const double rho = 0.99;
  Mat3 P_f;
  P_f << sx * sx, 0.0, rho * sx * sz, 0.0, sx * sx, 0.0, rho * sx * sz, 0.0, sz * sz;
  prior.P.bottomRightCorner<3, 3>() = P_f;
  const Vec2 h = *observe_feature(camera, prior.T_world_cam(), prior.p_world_feature(0));
  const std::vector<Observation> observations = {{0, h - Vec2(80.0, 0.0)}};

  EkfState ekf = prior;
  ASSERT_TRUE(update(ekf, observations, camera, UpdateConfig{}).ok());
  ASSERT_FALSE(observe_feature(camera, ekf.T_world_cam(), ekf.p_world_feature(0)).has_value())
      << "the EKF step should put the feature behind the camera";
  EkfState state = prior;
  const UpdateResult result = update(state, observations, camera, iterated(5, 0.0));
  ASSERT_TRUE(result.ok());
  EXPECT_EQ(result.stop, IterationStop::not_linearizable);
  EXPECT_EQ(result.iterations, 1u);
  EXPECT_TRUE(same_bits(state, ekf));
}

}  // namespace
}  // namespace ekfslam::filter
