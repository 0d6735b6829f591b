#include "ekfslam/eval/trajectory_metrics.hpp"

#include <cmath>
#include <nlohmann/json.hpp>
#include <string>

#include "ekfslam/core/error.hpp"
#include "ekfslam/eval/association.hpp"
#include "ekfslam/eval/ate.hpp"
#include "ekfslam/eval/endpoint_error.hpp"

namespace ekfslam::eval {
namespace {

void require_finite(const io::Trajectory& trajectory, const char* name) {
  for (std::size_t i = 0; i < trajectory.size(); ++i) {
    const io::StampedPose& pose = trajectory[i];
    if (!std::isfinite(pose.timestamp) || !pose.T_world_cam.t.allFinite() ||
        !pose.T_world_cam.q.allFinite()) {
      throw InputError(std::string("pose ") + std::to_string(i) + " of the " + name +
                       " has non-finite values");
    }
  }
}

// NaN and infinities become null (JSON has no such numbers).
nlohmann::json number(double value) {
  return std::isfinite(value) ? nlohmann::json(value) : nlohmann::json(nullptr);
}

}  // namespace

TrajectoryMetrics evaluate_trajectory(const io::Trajectory& gt, const io::Trajectory& est,
                                      const EvalOptions& options) {
  require_finite(gt, "ground truth");
  require_finite(est, "estimate");
  const std::vector<IndexPair> pairs = associate(gt, est, options.max_dt_s);
  require_overlap(gt, est, pairs);

  TrajectoryMetrics m;
  m.gt_poses = gt.size();
  m.est_poses = est.size();
  m.pairs = pairs.size();
  m.max_dt_s = options.max_dt_s;

  const AteResult ate = compute_ate(gt, est, pairs);
  m.ate_rmse_m = ate.stats.rmse;
  m.ate_mean_m = ate.stats.mean;
  m.ate_median_m = ate.stats.median;
  m.ate_max_m = ate.stats.max;
  m.ate_T_gt_est = ate.T_gt_est;
  m.ate_alignment_degenerate = ate.alignment_degenerate;

  const RpeResult rpe = compute_rpe(gt, est, pairs, options.rpe);
  m.rpe_pairs = rpe.segments.size();
  m.rpe_delta_s = options.rpe.delta_s;
  m.rpe_trans_rmse_m_per_s = rpe.trans_m_per_s.rmse;
  m.rpe_trans_mean_m_per_s = rpe.trans_m_per_s.mean;
  m.rpe_rot_rmse_deg_per_s = rpe.rot_deg_per_s.rmse;
  m.rpe_rot_mean_deg_per_s = rpe.rot_deg_per_s.mean;
  m.rpe_rot_gain = rpe.rot_gain;
  m.rpe_trans_gain = rpe.trans_gain;

  const EndpointError endpoint = compute_endpoint_error(gt, est, pairs);
  m.endpoint_error_m = endpoint.error_m;
  m.path_length_m = endpoint.length_m;
  m.epen_pct = endpoint.epen_pct;

  const EndpointError loop = compute_loop_closure_error(est);
  m.loop_closure_error_m = loop.error_m;
  m.est_path_length_m = loop.length_m;
  m.loop_epen_pct = loop.epen_pct;
  return m;
}

LoopMetrics evaluate_loop(const io::Trajectory& est) {
  require_finite(est, "estimate");
  const EndpointError loop = compute_loop_closure_error(est);
  LoopMetrics m;
  m.est_poses = est.size();
  m.loop_closure_error_m = loop.error_m;
  m.est_path_length_m = loop.length_m;
  m.loop_epen_pct = loop.epen_pct;
  return m;
}

nlohmann::json to_json(const TrajectoryMetrics& m) {
  const Vec3& t = m.ate_T_gt_est.t;
  const Quat& q = m.ate_T_gt_est.q;
  return {
      {"gt_poses", m.gt_poses},
      {"est_poses", m.est_poses},
      {"pairs", m.pairs},
      {"max_dt_s", number(m.max_dt_s)},
      {"ate_rmse_m", number(m.ate_rmse_m)},
      {"ate_mean_m", number(m.ate_mean_m)},
      {"ate_median_m", number(m.ate_median_m)},
      {"ate_max_m", number(m.ate_max_m)},
      {"ate_alignment",
       nlohmann::json::object(
           {{"t", nlohmann::json::array({number(t.x()), number(t.y()), number(t.z())})},
            {"q_wxyz",
             nlohmann::json::array({number(q[0]), number(q[1]), number(q[2]), number(q[3])})}})},
      {"ate_alignment_degenerate", m.ate_alignment_degenerate},
      {"rpe_pairs", m.rpe_pairs},
      {"rpe_delta_s", number(m.rpe_delta_s)},
      {"rpe_trans_rmse_m_per_s", number(m.rpe_trans_rmse_m_per_s)},
      {"rpe_trans_mean_m_per_s", number(m.rpe_trans_mean_m_per_s)},
      {"rpe_rot_rmse_deg_per_s", number(m.rpe_rot_rmse_deg_per_s)},
      {"rpe_rot_mean_deg_per_s", number(m.rpe_rot_mean_deg_per_s)},
      {"rpe_rot_gain", number(m.rpe_rot_gain)},
      {"rpe_trans_gain", number(m.rpe_trans_gain)},
      {"endpoint_error_m", number(m.endpoint_error_m)},
      {"path_length_m", number(m.path_length_m)},
      {"epen_pct", number(m.epen_pct)},
      {"epen_length_source", "ground_truth"},
      {"loop_closure_error_m", number(m.loop_closure_error_m)},
      {"est_path_length_m", number(m.est_path_length_m)},
      {"loop_epen_pct", number(m.loop_epen_pct)},
  };
}

nlohmann::json to_json(const LoopMetrics& m) {
  return {
      {"est_poses", m.est_poses},
      {"loop_closure_error_m", number(m.loop_closure_error_m)},
      {"est_path_length_m", number(m.est_path_length_m)},
      {"loop_epen_pct", number(m.loop_epen_pct)},
      {"epen_length_source", "estimate"},
  };
}

}  // namespace ekfslam::eval
