#include "ekfslam/eval/trajectory_nees.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <vector>

#include "ekfslam/core/chi_square.hpp"
#include "ekfslam/core/error.hpp"
#include "ekfslam/core/pose_error.hpp"
#include "ekfslam/eval/association.hpp"
#include "ekfslam/eval/error_stats.hpp"

namespace ekfslam::eval {
namespace {

constexpr double kSameStampS = 1e-6;

/// eᵀ Σ⁻¹ e, or nullopt when Σ is not positive definite.
template <int N>
std::optional<double> mahalanobis(const Eigen::Matrix<double, N, 1>& e,
                                  const Eigen::Matrix<double, N, N>& sigma) {
  const Eigen::LLT<Eigen::Matrix<double, N, N>> llt(sigma);
  if (llt.info() != Eigen::Success) {
    return std::nullopt;
  }
  return e.dot(llt.solve(e));
}

NeesStats stats(double dof, const std::vector<double>& values) {
  NeesStats s;
  s.dof = dof;
  s.lower = core::chi_square_quantile(0.025, dof);
  s.upper = core::chi_square_quantile(0.975, dof);
  const ErrorStats summary = summarize(values);
  s.mean = summary.mean;
  s.median = summary.median;
  const auto inside = std::count_if(values.begin(), values.end(),
                                    [&](double v) { return v >= s.lower && v <= s.upper; });
  s.inside_fraction = values.empty()
                          ? std::numeric_limits<double>::quiet_NaN()
                          : static_cast<double>(inside) / static_cast<double>(values.size());
  return s;
}

nlohmann::json to_json(const NeesStats& s) {
  const auto number = [](double v) -> nlohmann::json {
    return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
  };
  return {
      {"dof", s.dof},     {"mean", number(s.mean)}, {"median", number(s.median)},
      {"lower", s.lower}, {"upper", s.upper},       {"inside_fraction", number(s.inside_fraction)}};
}

}  // namespace

std::vector<std::optional<std::size_t>> covariance_of_each_pose(
    const io::Trajectory& est, const io::PoseCovariances& covariances) {
  std::vector<std::size_t> order(est.size());
  for (std::size_t i = 0; i < order.size(); ++i) {
    order[i] = i;
  }
  std::sort(order.begin(), order.end(),
            [&](std::size_t a, std::size_t b) { return est[a].timestamp < est[b].timestamp; });
  std::vector<std::optional<std::size_t>> of_pose(est.size());
  for (std::size_t c = 0; c < covariances.size(); ++c) {
    const double t = covariances[c].timestamp;
    const auto it = std::lower_bound(order.begin(), order.end(), t - kSameStampS,
                                     [&](std::size_t i, double v) { return est[i].timestamp < v; });
    if (it == order.end() || std::abs(est[*it].timestamp - t) >= kSameStampS) {
      throw InputError("the pose covariance at t = " + std::to_string(t) +
                       " s has no pose in the estimated trajectory: give the "
                       "pose_covariance.txt written with that trajectory");
    }
    of_pose[*it] = c;
  }
  return of_pose;
}

PoseNeesSamples pose_nees_samples(const io::Trajectory& gt, const io::Trajectory& est,
                                  const io::PoseCovariances& covariances, double max_dt_s) {
  const std::vector<std::optional<std::size_t>> of_pose = covariance_of_each_pose(est, covariances);
  const std::vector<IndexPair> pairs = associate(gt, est, max_dt_s);
  require_overlap(gt, est, pairs);
  PoseNeesSamples out;
  for (const IndexPair& pair : pairs) {
    if (!of_pose[pair.est]) {
      continue;
    }
    const Mat6& sigma = covariances[*of_pose[pair.est]].covariance;
    const Vec6 e = core::minimal_pose_error(est[pair.est].T_world_cam, gt[pair.gt].T_world_cam);
    const auto pose = mahalanobis<6>(e, sigma);
    const auto position = mahalanobis<3>(e.head<3>(), sigma.topLeftCorner<3, 3>());
    const auto rotation = mahalanobis<3>(e.tail<3>(), sigma.bottomRightCorner<3, 3>());
    if (!pose || !position || !rotation) {  // blocks of a near-singular Σ can fail alone
      ++out.skipped;
      continue;
    }
    out.samples.push_back({est[pair.est].timestamp, *pose, *position, *rotation});
  }
  return out;
}

TrajectoryNees evaluate_nees(const io::Trajectory& gt, const io::Trajectory& est,
                             const io::PoseCovariances& covariances, double max_dt_s) {
  TrajectoryNees out;
  const PoseNeesSamples each = pose_nees_samples(gt, est, covariances, max_dt_s);
  const std::vector<PoseNeesSample>& samples = each.samples;
  out.skipped = each.skipped;
  std::vector<double> pose, position, rotation;
  for (const PoseNeesSample& s : samples) {
    pose.push_back(s.pose);
    position.push_back(s.position);
    rotation.push_back(s.rotation);
  }
  out.poses = samples.size();
  out.pose = stats(6.0, pose);
  out.position = stats(3.0, position);
  out.rotation = stats(3.0, rotation);
  return out;
}

nlohmann::json to_json(const TrajectoryNees& nees) {
  return {{"poses", nees.poses},
          {"skipped", nees.skipped},
          {"pose", to_json(nees.pose)},
          {"position", to_json(nees.position)},
          {"rotation", to_json(nees.rotation)}};
}

}  // namespace ekfslam::eval
