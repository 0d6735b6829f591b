#include "ekfslam/filter/state_operations.hpp"

#include <stdexcept>
#include <string>
#include <vector>

#include "ekfslam/core/quaternion.hpp"
#include "ekfslam/filter/feature_initialization.hpp"
#include "ekfslam/filter/motion_model.hpp"

namespace ekfslam::filter {

bool predict(EkfState& state, const core::Pose& T_prev_cur, const Mat7& Q) {
  if (!T_prev_cur.t.allFinite() || !T_prev_cur.q.allFinite() || !Q.allFinite()) {
    return false;
  }
  Mat7 F;
  Mat7 G;
  const core::Pose T_world_cam = propagate_pose(state.T_world_cam(), T_prev_cur, &F, &G);
  state.x.head<kPoseSize>() = to_vector(T_world_cam);

  MatX& P = state.P;
  const Mat7 P_ss = P.topLeftCorner<kPoseSize, kPoseSize>();
  Mat7 P_ss_new = F * P_ss * F.transpose() + G * Q * G.transpose();
  P.topLeftCorner<kPoseSize, kPoseSize>() = 0.5 * (P_ss_new + P_ss_new.transpose());
  // P_sf ← F P_sf one feature at a time (fixed-size, no temporaries on the heap).
  for (std::size_t i = 0; i < state.feature_count(); ++i) {
    const Eigen::Index c = feature_offset(i);
    const Mat73 P_sf = F * P.block<kPoseSize, kFeatureSize>(0, c);
    P.block<kPoseSize, kFeatureSize>(0, c) = P_sf;
    P.block<kFeatureSize, kPoseSize>(c, 0) = P_sf.transpose();
  }
  return true;
}

void add_features(EkfState& state, std::span<const NewFeature> new_features) {
  if (new_features.empty()) {
    return;
  }
  const Eigen::Index n_old = state.dimension();
  const Eigen::Index n_new = n_old + kFeatureSize * static_cast<Eigen::Index>(new_features.size());
  state.x.conservativeResize(n_new);
  state.P.conservativeResize(n_new, n_new);
  state.features.reserve(state.features.size() + new_features.size());

  const core::Pose T_world_cam = state.T_world_cam();
  const Mat7 P_ss = state.P.topLeftCorner<kPoseSize, kPoseSize>();
  MatX& P = state.P;
  Eigen::Index c = n_old;  // the new feature's offset; P is valid up to c
  for (const NewFeature& nf : new_features) {
    Mat37 J_f_pose;
    Mat3 J_f_pcam;
    state.x.segment<3>(c) = feature_from_camera_point(T_world_cam, nf.p_cam, &J_f_pose, &J_f_pcam);
    // P_new,· = J_pose P_s· over every existing column (pose, old and earlier new features).
    P.block(c, 0, kFeatureSize, c).noalias() = J_f_pose * P.topLeftCorner(kPoseSize, c);
    P.block(0, c, c, kFeatureSize) = P.block(c, 0, kFeatureSize, c).transpose();
    const Mat3 P_ff =
        J_f_pose * P_ss * J_f_pose.transpose() + J_f_pcam * nf.cov_pcam * J_f_pcam.transpose();
    P.block<3, 3>(c, c) = 0.5 * (P_ff + P_ff.transpose());

    FeatureInfo info;
    info.id = state.next_feature_id++;
    info.descriptor_ref = nf.descriptor_ref;
    state.features.push_back(info);
    c += kFeatureSize;
  }
}

std::size_t add_feature(EkfState& state, const NewFeature& new_feature) {
  add_features(state, std::span<const NewFeature>(&new_feature, 1));
  return state.feature_count() - 1;
}

void remove_features(EkfState& state, std::span<const std::size_t> indices) {
  const std::size_t m = state.feature_count();
  std::vector<bool> removed(m, false);
  for (const std::size_t i : indices) {
    if (i >= m) {
      throw std::invalid_argument("remove_features: index " + std::to_string(i) +
                                  " out of range (" + std::to_string(m) + " features)");
    }
    removed[i] = true;
  }
  std::vector<Eigen::Index> kept_rows;  // state indices that survive
  kept_rows.reserve(static_cast<std::size_t>(state.dimension()));
  for (Eigen::Index r = 0; r < kPoseSize; ++r) {
    kept_rows.push_back(r);
  }
  std::size_t kept = 0;
  for (std::size_t i = 0; i < m; ++i) {
    if (removed[i]) {
      continue;
    }
    for (Eigen::Index k = 0; k < kFeatureSize; ++k) {
      kept_rows.push_back(feature_offset(i) + k);
    }
    state.features[kept++] = state.features[i];
  }
  if (kept == m) {
    return;
  }
  state.features.resize(kept);
  const VecX x = state.x(kept_rows);
  const MatX P = state.P(kept_rows, kept_rows);
  state.x = x;
  state.P = P;
}

void normalize_quaternion(EkfState& state) {
  Mat4 J;
  const Quat q = core::quat_normalize(state.x.segment<4>(kQuatOffset), &J);
  state.x.segment<4>(kQuatOffset) = q;
  MatX& P = state.P;
  const Eigen::Index n = P.rows();
  // P ← J_full P J_fullᵀ with J_full = I except J on the q block: the q rows become J P_q·,
  // the q columns their transpose, and the q block J P_qq Jᵀ (kept exactly symmetric).
  for (Eigen::Index c = 0; c < n; ++c) {
    if (c >= kQuatOffset && c < kQuatOffset + 4) {
      continue;
    }
    const Vec4 column = J * P.block<4, 1>(kQuatOffset, c);
    P.block<4, 1>(kQuatOffset, c) = column;
    P.block<1, 4>(c, kQuatOffset) = column.transpose();
  }
  const Mat4 P_qq = J * P.block<4, 4>(kQuatOffset, kQuatOffset) * J.transpose();
  P.block<4, 4>(kQuatOffset, kQuatOffset) = 0.5 * (P_qq + P_qq.transpose());
}

void symmetrize(MatX& P) {
  const Eigen::Index n = P.rows();
  for (Eigen::Index c = 0; c < n; ++c) {
    for (Eigen::Index r = c + 1; r < n; ++r) {
      const double mean = 0.5 * (P(r, c) + P(c, r));
      P(r, c) = mean;
      P(c, r) = mean;
    }
  }
}

}  // namespace ekfslam::filter
