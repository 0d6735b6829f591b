#include "ekfslam/frontend/anisotropic_fit.hpp"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <vector>

#include "ekfslam/core/random.hpp"
#include "ekfslam/core/rigid_fit.hpp"

namespace ekfslam::frontend {
namespace {

// Points 2–5 m in front of a camera, each with the covariance of a back-projected point:
// σ_along_ray along its ray, σ_across across it.
struct NoisyPairs {
  core::Pose T_dst_src;
  std::vector<Vec3> src, dst;
  std::vector<Mat3> src_cov, dst_cov;
};

Mat3 ray_covariance(const Vec3& p, double sigma_along, double sigma_across) {
  const Vec3 d = p.normalized();
  return sigma_across * sigma_across * (Mat3::Identity() - d * d.transpose()) +
         sigma_along * sigma_along * d * d.transpose();
}

Vec3 draw(core::RandomSource& rng, const Mat3& covariance) {
  const Eigen::LLT<Mat3> L(covariance);
  return L.matrixL() * rng.normal_vec3();
}

NoisyPairs make_pairs(core::RandomSource& rng, int n, double sigma_along, double sigma_across) {
  NoisyPairs s;
  s.T_dst_src.t = Vec3(0.05, -0.02, 0.1);
  s.T_dst_src.q = core::quat_from_rotation_vector(Vec3(0.01, 0.03, -0.02));
  for (int i = 0; i < n; ++i) {
    const Vec3 p_src(rng.uniform(-1.5, 1.5), rng.uniform(-1.0, 1.0), rng.uniform(2.0, 5.0));
    const Vec3 p_dst = s.T_dst_src.transform(p_src);
    s.src_cov.push_back(ray_covariance(p_src, sigma_along, sigma_across));
    s.dst_cov.push_back(ray_covariance(p_dst, sigma_along, sigma_across));
    s.src.push_back(p_src + draw(rng, s.src_cov.back()));
    s.dst.push_back(p_dst + draw(rng, s.dst_cov.back()));
  }
  return s;
}

TEST(AnisotropicFit, ConvergesToTheExactTransformWithoutNoise) {
  core::RandomSource rng(1);
  NoisyPairs s = make_pairs(rng, 30, 0.0, 0.0);
  for (auto& C : s.src_cov)
    C = ray_covariance(Vec3(0, 0, 1), 0.03, 0.001);
  for (auto& C : s.dst_cov)
    C = ray_covariance(Vec3(0, 0, 1), 0.03, 0.001);
  core::Pose init = s.T_dst_src;
  init.t += Vec3(0.05, 0.05, -0.05);
  init.q = core::quat_multiply(core::quat_from_rotation_vector(Vec3(0.05, -0.03, 0.02)), init.q);
  const auto T = refine_rigid_transform(s.src, s.dst, s.src_cov, s.dst_cov, init);
  ASSERT_TRUE(T.has_value());
  EXPECT_LT((T->t - s.T_dst_src.t).norm(), 1e-9);
  EXPECT_LT(core::rotation_angle_between(T->q, s.T_dst_src.q), 1e-9);
}

TEST(AnisotropicFit, BeatsHornWhenRangeNoiseDominates) {
  // ToF-like noise: 3 cm along the ray, 2 mm across it. Over 40 seeded trials the
  // refined translation and rotation errors must average well below Horn's.
  core::RandomSource rng(2);
  double horn_t = 0, horn_r = 0, refined_t = 0, refined_r = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const NoisyPairs s = make_pairs(rng, 40, 0.03, 0.002);
    const auto horn = core::fit_rigid_transform(s.src, s.dst);
    ASSERT_TRUE(horn.has_value());
    const auto refined = refine_rigid_transform(s.src, s.dst, s.src_cov, s.dst_cov, *horn);
    ASSERT_TRUE(refined.has_value());
    horn_t += (horn->t - s.T_dst_src.t).norm();
    horn_r += core::rotation_angle_between(horn->q, s.T_dst_src.q);
    refined_t += (refined->t - s.T_dst_src.t).norm();
    refined_r += core::rotation_angle_between(refined->q, s.T_dst_src.q);
  }
  RecordProperty("horn_mean_translation_error_mm", std::to_string(horn_t / 40 * 1000));
  RecordProperty("refined_mean_translation_error_mm", std::to_string(refined_t / 40 * 1000));
  EXPECT_LT(refined_t, 0.6 * horn_t);
  EXPECT_LT(refined_r, 0.6 * horn_r);
}

/// The fit's cost at T: Σ rᵢᵀ (Σ_dst,i + R Σ_src,i Rᵀ)⁻¹ rᵢ.
double fit_cost(const std::vector<Vec3>& src, const std::vector<Vec3>& dst,
                const std::vector<Mat3>& src_cov, const std::vector<Mat3>& dst_cov,
                const core::Pose& T) {
  const Mat3 R = T.rotation();
  double cost = 0.0;
  for (std::size_t i = 0; i < src.size(); ++i) {
    const Vec3 r = dst[i] - T.transform(src[i]);
    cost += r.dot(Eigen::LLT<Mat3>(dst_cov[i] + R * src_cov[i] * R.transpose()).solve(r));
  }
  return cost;
}

TEST(AnisotropicFit, NeverEndsAboveItsStartOnNearlyDegenerateResamples) {
  // As the bootstrap resamples VRO's inliers: 8 pairs with ToF-like noise, drawn with
  // replacement, so that some resamples hold 3–4 distinct points, nearly collinear. Gauss–
  // Newton without a step check took such a resample kilometres away (an ekf run on
  // stress-notexture with vro.fit: anisotropic, 2026-12-24: a bootstrap covariance of 10⁹
  // m², and a cost above Horn's start in 5 of these 300 trials). The refined cost must never
  // be above Horn's; with well-spread points the refit stays near it too (along one edge the
  // rotation about the edge is not determined: a refit metres away can fit better, and it is
  // the bootstrap's spread that says so, VisualRangeOdometry.UninformativeCovarianceIsAFailure).
  core::RandomSource rng(4);
  int refined_count = 0;
  for (int trial = 0; trial < 300; ++trial) {
    NoisyPairs s = make_pairs(rng, 8, 0.03, 0.002);
    if (trial % 2 == 1) {
      // Keypoints along one edge (a box's corner, as on a textureless wall): 1.5 m long,
      // 1 cm across.
      for (std::size_t i = 0; i < 8; ++i) {
        const Vec3 p_src(0.3 + rng.normal(0.0, 0.01), -0.75 + 0.2 * static_cast<double>(i),
                         3.0 + rng.normal(0.0, 0.01));
        s.src_cov[i] = ray_covariance(p_src, 0.03, 0.002);
        s.dst_cov[i] = ray_covariance(s.T_dst_src.transform(p_src), 0.03, 0.002);
        s.src[i] = p_src + draw(rng, s.src_cov[i]);
        s.dst[i] = s.T_dst_src.transform(p_src) + draw(rng, s.dst_cov[i]);
      }
    }
    std::vector<Vec3> src(8), dst(8);
    std::vector<Mat3> src_cov(8), dst_cov(8);
    for (std::size_t i = 0; i < 8; ++i) {
      const std::size_t j = rng.uniform_index(8);
      src[i] = s.src[j];
      dst[i] = s.dst[j];
      src_cov[i] = s.src_cov[j];
      dst_cov[i] = s.dst_cov[j];
    }
    const auto horn = core::fit_rigid_transform(src, dst);
    if (!horn) {
      continue;
    }
    const auto refined = refine_rigid_transform(src, dst, src_cov, dst_cov, *horn);
    if (!refined) {
      continue;
    }
    ++refined_count;
    EXPECT_LE(fit_cost(src, dst, src_cov, dst_cov, *refined),
              fit_cost(src, dst, src_cov, dst_cov, *horn) * (1.0 + 1e-9) + 1e-12)
        << "trial " << trial;
    if (trial % 2 == 0) {
      EXPECT_LT((refined->t - horn->t).norm(), 1.0) << "trial " << trial;
    }
  }
  EXPECT_GT(refined_count, 200);
}

TEST(AnisotropicFit, BadInputIsAFailureValue) {
  core::RandomSource rng(3);
  NoisyPairs s = make_pairs(rng, 10, 0.01, 0.001);
  const core::Pose T0 = s.T_dst_src;
  EXPECT_FALSE(refine_rigid_transform(std::span(s.src).first(2), std::span(s.dst).first(2),
                                      std::span(s.src_cov).first(2), std::span(s.dst_cov).first(2),
                                      T0));
  EXPECT_FALSE(refine_rigid_transform(s.src, s.dst, std::span(s.src_cov).first(9), s.dst_cov, T0));
  s.src_cov[4] = -Mat3::Identity();
  s.dst_cov[4] = Mat3::Zero();
  EXPECT_FALSE(refine_rigid_transform(s.src, s.dst, s.src_cov, s.dst_cov, T0));
}

}  // namespace
}  // namespace ekfslam::frontend
