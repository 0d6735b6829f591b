#include "ekfslam/filter/state_operations.hpp"

#include <stdexcept>
#include <string>
#include <vector>

#include "ekfslam/core/quaternion.hpp"
#include "ekfslam/filter/feature_initialization.hpp"
#include "ekfslam/filter/motion_model.hpp"
#include "ekfslam/filter/observation_model.hpp"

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
  if (state.has_origin) {
    const Eigen::Index o = state.origin_offset();
    const Mat7 P_so = F * P.block<kPoseSize, kOriginSize>(0, o);
    P.block<kPoseSize, kOriginSize>(0, o) = P_so;
    P.block<kOriginSize, kPoseSize>(o, 0) = P_so.transpose();
  }
  return true;
}

void add_features(EkfState& state, std::span<const NewFeature> new_features) {
  if (new_features.empty()) {
    return;
  }
  const Eigen::Index n_old = state.dimension();
  const Eigen::Index tail = state.has_origin ? kOriginSize : 0;
  const Eigen::Index first = n_old - tail;  // the first new feature's offset
  const Eigen::Index n_new = n_old + kFeatureSize * static_cast<Eigen::Index>(new_features.size());
  const Eigen::Index o = n_new - tail;  // the origin's offset afterwards
  state.x.conservativeResize(n_new);
  state.P.conservativeResize(n_new, n_new);
  state.features.reserve(state.features.size() + new_features.size());
  MatX& P = state.P;
  if (tail > 0) {  // the origin block moves behind the new features
    const Vec7 x_o = state.x.segment<kOriginSize>(first);
    const MatX P_o = P.block(first, 0, tail, n_old);
    state.x.segment<kOriginSize>(o) = x_o;
    P.block(o, 0, tail, first) = P_o.leftCols(first);
    P.block(0, o, first, tail) = P_o.leftCols(first).transpose();
    P.block(o, o, tail, tail) = P_o.rightCols(tail);
  }

  const core::Pose T_world_cam = state.T_world_cam();
  const Mat7 P_ss = state.P.topLeftCorner<kPoseSize, kPoseSize>();
  Eigen::Index c = first;  // the new feature's offset; P is valid up to c (and the origin)
  for (const NewFeature& nf : new_features) {
    Mat37 J_f_pose;
    Mat3 J_f_pcam;
    state.x.segment<3>(c) = feature_from_camera_point(T_world_cam, nf.p_cam, &J_f_pose, &J_f_pcam);
    // P_new,· = J_pose P_s· over every existing column (pose, old and earlier new features).
    P.block(c, 0, kFeatureSize, c).noalias() = J_f_pose * P.topLeftCorner(kPoseSize, c);
    P.block(0, c, c, kFeatureSize) = P.block(c, 0, kFeatureSize, c).transpose();
    if (tail > 0) {
      P.block(c, o, kFeatureSize, tail).noalias() = J_f_pose * P.block(0, o, kPoseSize, tail);
      P.block(o, c, tail, kFeatureSize) = P.block(c, o, kFeatureSize, tail).transpose();
    }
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
  const Eigen::Index origin = state.origin_offset();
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
  for (Eigen::Index r = 0; state.has_origin && r < kOriginSize; ++r) {
    kept_rows.push_back(origin + r);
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

namespace {

// The quaternion at x.segment<4>(offset) normalized, with its Jacobian applied to P.
void normalize_quaternion_at(EkfState& state, Eigen::Index offset) {
  Mat4 J;
  const Quat q = core::quat_normalize(state.x.segment<4>(offset), &J);
  state.x.segment<4>(offset) = q;
  MatX& P = state.P;
  const Eigen::Index n = P.rows();
  // P ← J_full P J_fullᵀ with J_full = I except J on the q block: the q rows become J P_q·,
  // the q columns their transpose, and the q block J P_qq Jᵀ (kept exactly symmetric).
  for (Eigen::Index c = 0; c < n; ++c) {
    if (c >= offset && c < offset + 4) {
      continue;
    }
    const Vec4 column = J * P.block<4, 1>(offset, c);
    P.block<4, 1>(offset, c) = column;
    P.block<1, 4>(c, offset) = column.transpose();
  }
  const Mat4 P_qq = J * P.block<4, 4>(offset, offset) * J.transpose();
  P.block<4, 4>(offset, offset) = 0.5 * (P_qq + P_qq.transpose());
}

}  // namespace

void normalize_quaternion(EkfState& state) {
  normalize_quaternion_at(state, kQuatOffset);
  if (state.has_origin) {
    normalize_quaternion_at(state, state.origin_offset() + kQuatOffset);
  }
}

core::Pose reanchor(EkfState& state) {
  const core::Pose T = state.T_world_cam();
  const Eigen::Index n = state.dimension();
  const Eigen::Index n3 = kFeatureSize * static_cast<Eigen::Index>(state.feature_count());
  // J = ∂x′/∂x by blocks: pose rows 0; feature rows [A_i, Rᵀ at f_i]; origin rows [G, F]
  // (o′ = o ⊕ T, the motion model's Jacobians).
  MatX A(n3, kPoseSize);
  Mat3 Rt = core::rotation_matrix(T.q).transpose();
  for (std::size_t i = 0; i < state.feature_count(); ++i) {
    const Eigen::Index c = feature_offset(i);
    Mat37 J_pose;
    state.x.segment<3>(c) = camera_frame_point(T, state.x.segment<3>(c), &J_pose, &Rt);
    A.middleRows<3>(c - kPoseSize) = J_pose;
  }
  Mat7 F = Mat7::Zero();
  Mat7 G = Mat7::Zero();
  if (state.has_origin) {
    state.x.segment<kOriginSize>(state.origin_offset()) =
        to_vector(propagate_pose(state.origin(), T, &F, &G));
  }
  const auto times_J = [&](const MatX& M) {  // J M
    MatX JM(n, M.cols());
    JM.topRows<kPoseSize>().setZero();
    JM.middleRows(kPoseSize, n3).noalias() = A * M.topRows<kPoseSize>();
    for (Eigen::Index r = kPoseSize; r < kPoseSize + n3; r += kFeatureSize) {
      JM.middleRows<3>(r).noalias() += Rt * M.middleRows<3>(r);
    }
    if (state.has_origin) {
      JM.bottomRows<kOriginSize>().noalias() =
          G * M.topRows<kPoseSize>() + F * M.bottomRows<kOriginSize>();
    }
    return JM;
  };
  const MatX JP = times_J(state.P);
  state.P = times_J(JP.transpose());  // J (J P)ᵀ = J P Jᵀ, P symmetric
  symmetrize(state.P);
  state.x.head<kPoseSize>() = to_vector(core::Pose{});
  return T;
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
