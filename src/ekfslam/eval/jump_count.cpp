#include "ekfslam/eval/jump_count.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <vector>

#include "ekfslam/core/quaternion.hpp"
#include "ekfslam/eval/association.hpp"
#include "ekfslam/eval/trajectory_nees.hpp"

namespace ekfslam::eval {
namespace {

/// sqrt of the largest eigenvalue of a symmetric 3×3 block: the σ along its worst axis.
double largest_sigma(const Mat3& block) {
  const Eigen::SelfAdjointEigenSolver<Mat3> solver(block, Eigen::EigenvaluesOnly);
  return std::sqrt(std::max(0.0, solver.eigenvalues().maxCoeff()));
}

/// The excess over the truth in units of σ (+∞ for a positive excess with σ = 0).
double excess_in_sigmas(double excess, double sigma) {
  if (sigma > 0.0) {
    return excess / sigma;
  }
  return excess > 0.0 ? std::numeric_limits<double>::infinity() : 0.0;
}

}  // namespace

JumpCount count_jumps(const io::Trajectory& gt, const io::Trajectory& est,
                      const io::PoseCovariances& covariances, double max_dt_s, double sigmas) {
  const std::vector<std::optional<std::size_t>> of_pose = covariance_of_each_pose(est, covariances);
  std::vector<IndexPair> pairs = associate(gt, est, max_dt_s);
  require_overlap(gt, est, pairs);
  std::sort(pairs.begin(), pairs.end(), [&](const IndexPair& a, const IndexPair& b) {
    return est[a.est].timestamp < est[b.est].timestamp;
  });
  JumpCount out;
  out.sigmas = sigmas;
  for (std::size_t k = 1; k < pairs.size(); ++k) {
    const auto& c = of_pose[pairs[k].est];
    if (!c) {
      continue;
    }
    const core::Pose& a = est[pairs[k - 1].est].T_world_cam;
    const core::Pose& b = est[pairs[k].est].T_world_cam;
    const core::Pose& a_true = gt[pairs[k - 1].gt].T_world_cam;
    const core::Pose& b_true = gt[pairs[k].gt].T_world_cam;
    const Mat6& sigma = covariances[*c].covariance;
    const double translation = excess_in_sigmas((b.t - a.t).norm() - (b_true.t - a_true.t).norm(),
                                                largest_sigma(sigma.topLeftCorner<3, 3>()));
    const double rotation = excess_in_sigmas(
        core::rotation_angle_between(a.q, b.q) - core::rotation_angle_between(a_true.q, b_true.q),
        largest_sigma(sigma.bottomRightCorner<3, 3>()));
    ++out.steps;
    out.translation_jumps += translation > sigmas ? 1 : 0;
    out.rotation_jumps += rotation > sigmas ? 1 : 0;
    out.jumps += translation > sigmas || rotation > sigmas ? 1 : 0;
    out.max_translation_excess = std::max(out.max_translation_excess, translation);
    out.max_rotation_excess = std::max(out.max_rotation_excess, rotation);
  }
  return out;
}

nlohmann::json to_json(const JumpCount& jumps) {
  const auto number = [](double v) -> nlohmann::json {
    return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
  };
  return {{"sigmas", jumps.sigmas},
          {"steps", jumps.steps},
          {"jumps", jumps.jumps},
          {"translation_jumps", jumps.translation_jumps},
          {"rotation_jumps", jumps.rotation_jumps},
          {"max_translation_excess", number(jumps.max_translation_excess)},
          {"max_rotation_excess", number(jumps.max_rotation_excess)}};
}

}  // namespace ekfslam::eval
