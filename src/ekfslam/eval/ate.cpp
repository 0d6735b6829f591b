#include "ekfslam/eval/ate.hpp"

#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <optional>

#include "ekfslam/core/rigid_fit.hpp"

namespace ekfslam::eval {
namespace {

// The least-squares rigid fit when core::fit_rigid_transform declines a degenerate set.
// With one set collinear or coincident the cross-covariance H = Σ aᵢ bᵢᵀ (centred points)
// has rank ≤ 1, H ≈ σ u vᵀ, and trace(R H) = σ vᵀ R u is maximal for any R with R u = v.
core::Pose fit_degenerate(const std::vector<Vec3>& src, const std::vector<Vec3>& dst) {
  Vec3 c_src = Vec3::Zero();
  Vec3 c_dst = Vec3::Zero();
  for (std::size_t i = 0; i < src.size(); ++i) {
    c_src += src[i];
    c_dst += dst[i];
  }
  c_src /= static_cast<double>(src.size());
  c_dst /= static_cast<double>(dst.size());
  Mat3 H = Mat3::Zero();
  for (std::size_t i = 0; i < src.size(); ++i) {
    H += (src[i] - c_src) * (dst[i] - c_dst).transpose();
  }
  core::Pose T;
  const Eigen::JacobiSVD<Mat3> svd(H, Eigen::ComputeFullU | Eigen::ComputeFullV);
  if (svd.singularValues()[0] > 0.0) {
    const Mat3 R = Eigen::Quaterniond::FromTwoVectors(svd.matrixU().col(0), svd.matrixV().col(0))
                       .toRotationMatrix();
    T.q = core::quat_from_rotation_matrix(R);
  }
  T.t = c_dst - core::rotate(T.q, c_src);
  return T;
}

}  // namespace

AteResult compute_ate(const io::Trajectory& gt, const io::Trajectory& est,
                      const std::vector<IndexPair>& pairs) {
  require_overlap(gt, est, pairs);
  std::vector<Vec3> p_est;
  std::vector<Vec3> p_gt;
  p_est.reserve(pairs.size());
  p_gt.reserve(pairs.size());
  for (const IndexPair& pair : pairs) {
    p_est.push_back(est.at(pair.est).T_world_cam.t);
    p_gt.push_back(gt.at(pair.gt).T_world_cam.t);
  }

  AteResult result;
  const std::optional<core::Pose> fit = core::fit_rigid_transform(p_est, p_gt);
  result.alignment_degenerate = !fit;
  result.T_gt_est = fit ? *fit : fit_degenerate(p_est, p_gt);

  result.errors_m.reserve(pairs.size());
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    result.errors_m.push_back((p_gt[i] - result.T_gt_est.transform(p_est[i])).norm());
  }
  result.stats = summarize(result.errors_m);
  return result;
}

}  // namespace ekfslam::eval
