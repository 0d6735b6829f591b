// The chain's covariance from prefix sums (loop/chain_covariance.hpp) against the chain's
// numerical Jacobian and against compounding the links one by one (compound_covariance), for
// every pair of poses of random chains far from the world's origin.

#include "ekfslam/loop/chain_covariance.hpp"

#include <gtest/gtest.h>

#include <vector>

#include "ekfslam/core/pose_error.hpp"
#include "ekfslam/core/quaternion.hpp"
#include "ekfslam/loop/process_link.hpp"
#include "support/numerical_jacobian.hpp"
#include "support/random_pose.hpp"

namespace ekfslam::loop {
namespace {

/// T ⊕ δ in the minimal coordinates: (t + δt, q ⊗ exp(δθ)).
core::Pose perturb(const core::Pose& T, const Vec6& d) {
  return {T.t + d.head<3>(),
          core::quat_multiply(T.q, core::quat_from_rotation_vector(d.tail<3>()))};
}

struct Chain {
  std::vector<core::Pose> T_world;  ///< poses 0..n
  std::vector<core::Pose> links;    ///< links[k]: pose k → k + 1
  std::vector<Mat6> covariances;
  std::vector<ChainCovariance::Mark> marks;  ///< marks[k]: pose k's
};

Chain random_chain(core::RandomSource& rng, int links) {
  Chain chain;
  core::Pose start = test::random_pose(rng, 1.0, 2.0);
  start.t += Vec3(30.0, -5.0, 12.0);  // far from the origin: the lever arms are large
  chain.T_world.push_back(start);
  ChainCovariance prefix(start);
  chain.marks.push_back(prefix.last());
  for (int k = 0; k < links; ++k) {
    const core::Pose link = test::random_pose(rng, 0.5, 0.4);
    Mat6 A;
    for (int r = 0; r < 6; ++r) {
      for (int c = 0; c < 6; ++c) {
        A(r, c) = rng.normal(0.0, 0.03);
      }
    }
    const Mat6 C = A * A.transpose() + 1e-6 * Mat6::Identity();
    chain.links.push_back(link);
    chain.covariances.push_back(C);
    chain.T_world.push_back(core::compose(chain.T_world.back(), link));
    prefix.append(chain.T_world.back(), C);
    chain.marks.push_back(prefix.last());
  }
  return chain;
}

/// The prefix sums' covariance of T_i_j, j the chain's last pose.
Mat6 from_prefix(const Chain& chain, std::size_t i) {
  ChainCovariance prefix(chain.T_world.front());
  for (std::size_t k = 0; k < chain.links.size(); ++k) {
    prefix.append(chain.T_world[k + 1], chain.covariances[k]);
  }
  return prefix.to_last(chain.marks[i]);
}

TEST(ChainCovariance, IsTheChainsNumericalJacobian) {
  core::RandomSource rng(7);
  for (int trial = 0; trial < 3; ++trial) {
    const Chain chain = random_chain(rng, 6);
    const std::size_t n = chain.links.size();
    for (std::size_t i = 0; i < n; ++i) {
      // T_i_j = link_i ∘ … ∘ link_{n−1}, each link perturbed in its minimal coordinates.
      const std::size_t m = n - i;
      const auto f = [&](const Eigen::VectorXd& d) -> Eigen::VectorXd {
        core::Pose T;
        for (std::size_t k = 0; k < m; ++k) {
          T = core::compose(T, perturb(chain.links[i + k], d.segment<6>(6 * k)));
        }
        core::Pose T0;
        for (std::size_t k = 0; k < m; ++k) {
          T0 = core::compose(T0, chain.links[i + k]);
        }
        return core::minimal_pose_error(T0, T);
      };
      const Eigen::MatrixXd J =
          test::numerical_jacobian(f, Eigen::VectorXd::Zero(static_cast<Eigen::Index>(6 * m)));
      Mat6 expected = Mat6::Zero();
      for (std::size_t k = 0; k < m; ++k) {
        const auto Jk = J.middleCols<6>(static_cast<Eigen::Index>(6 * k));
        expected += Jk * chain.covariances[i + k] * Jk.transpose();
      }
      EXPECT_LT((from_prefix(chain, i) - expected).norm(), 1e-6 * expected.norm())
          << "trial " << trial << ", from pose " << i;
    }
  }
}

TEST(ChainCovariance, IsCompoundingTheLinksOneByOne) {
  // The backward pass LoopClosure made before: C_i_j = compound(link_i, C_i, T_{i+1}_j, C).
  core::RandomSource rng(11);
  const Chain chain = random_chain(rng, 40);
  const std::size_t n = chain.links.size();
  core::Pose T_i_j;
  Mat6 C_i_j = Mat6::Zero();
  for (std::size_t i = n; i-- > 0;) {
    C_i_j = compound_covariance(chain.links[i], chain.covariances[i], T_i_j, C_i_j);
    T_i_j = core::compose(chain.links[i], T_i_j);
    EXPECT_LT((from_prefix(chain, i) - C_i_j).norm(), 1e-9 * C_i_j.norm()) << "from pose " << i;
  }
  EXPECT_EQ(from_prefix(chain, n), Mat6::Zero());  // a pose with itself
}

}  // namespace
}  // namespace ekfslam::loop
