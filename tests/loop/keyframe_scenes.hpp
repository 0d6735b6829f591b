#pragma once
// Synthetic keyframes for the tests of loop closure: landmarks with descriptors, a sequence of
// true camera poses, the online poses a drifting odometry would report, and at each pose the
// keyframe the camera would take (the landmarks it sees, in its frame, with their
// descriptors).

#include <algorithm>
#include <cmath>
#include <vector>

#include "ekfslam/core/pose.hpp"
#include "ekfslam/core/quaternion.hpp"
#include "ekfslam/core/random.hpp"
#include "ekfslam/frontend/features.hpp"
#include "ekfslam/loop/keyframe.hpp"
#include "loop/pose_graph_scenes.hpp"

namespace ekfslam::test {

constexpr std::size_t kDescriptorDimension = 16;

struct Landmarks {
  std::vector<Vec3> p_world;
  std::vector<std::vector<float>> descriptors;
};

/// `n` landmarks uniform in the box [lo, hi], each with a random descriptor.
inline Landmarks random_landmarks(std::size_t n, const Vec3& lo, const Vec3& hi,
                                  core::RandomSource& rng) {
  Landmarks l;
  for (std::size_t i = 0; i < n; ++i) {
    l.p_world.push_back(Vec3(rng.uniform(lo.x(), hi.x()), rng.uniform(lo.y(), hi.y()),
                             rng.uniform(lo.z(), hi.z())));
    std::vector<float> d(kDescriptorDimension);
    for (float& v : d) {
      v = static_cast<float>(rng.uniform());
    }
    l.descriptors.push_back(d);
  }
  return l;
}

/// The 7×7 covariance over [r, q] whose minimal form (core::minimal_pose_covariance) at q is
/// diag(σ_t² I, σ_r² I).
inline Mat7 pose_covariance_7(const Quat& q, double sigma_t, double sigma_r) {
  Mat7 P = Mat7::Zero();
  P.topLeftCorner<3, 3>() = sigma_t * sigma_t * Mat3::Identity();
  P.bottomRightCorner<4, 4>() = 0.25 * sigma_r * sigma_r * (Mat4::Identity() - q * q.transpose());
  return P;
}

/// diag(σ_t² I, σ_r² I) over [δt; δθ].
inline Mat6 diagonal_covariance(double sigma_t, double sigma_r) {
  Mat6 C = Mat6::Zero();
  C.diagonal().head<3>().setConstant(sigma_t * sigma_t);
  C.diagonal().tail<3>().setConstant(sigma_r * sigma_r);
  return C;
}

struct KeyframeSequence {
  std::vector<core::Pose> true_poses;
  std::vector<loop::Keyframe> keyframes;  ///< online poses: dead reckoning of noisy links
  Mat6 link_covariance = Mat6::Identity();
};

/// Keyframes at `true_poses`; link i → i+1 measured with noise (σ_t, σ_r); each keyframe:
/// the (at most 150) landmarks nearest its true pose within `view_m`, seen with 1 cm noise
/// in its camera frame, their descriptors with noise 0.01.
inline KeyframeSequence keyframe_sequence(const std::vector<core::Pose>& true_poses,
                                          const Landmarks& landmarks, double sigma_t,
                                          double sigma_r, double view_m, core::RandomSource& rng) {
  KeyframeSequence s;
  s.true_poses = true_poses;
  s.link_covariance = diagonal_covariance(sigma_t, sigma_r);
  core::Pose online = true_poses.front();
  for (std::size_t i = 0; i < true_poses.size(); ++i) {
    if (i > 0) {
      const core::Pose T = core::compose(core::inverse(true_poses[i - 1]), true_poses[i]);
      online = core::compose(online, noisy_relative_pose(T, sigma_t, sigma_r, rng));
    }
    std::vector<std::pair<double, std::size_t>> near;
    for (std::size_t k = 0; k < landmarks.p_world.size(); ++k) {
      const double d = (landmarks.p_world[k] - true_poses[i].t).norm();
      if (d < view_m) {
        near.push_back({d, k});
      }
    }
    std::sort(near.begin(), near.end());
    near.resize(std::min<std::size_t>(near.size(), 150));
    frontend::FrameFeatures features;
    features.descriptors =
        frontend::Descriptors(frontend::DescriptorKind::float_l2, kDescriptorDimension);
    const core::Pose T_cam_world = core::inverse(true_poses[i]);
    for (const auto& [d, k] : near) {
      frontend::Keypoint kp;
      kp.p_cam = T_cam_world.transform(landmarks.p_world[k]) + rng.normal_vec3(0.01);
      kp.response = 1.0f;
      features.keypoints.push_back(kp);
      std::vector<float> desc = landmarks.descriptors[k];
      for (float& v : desc) {
        v += static_cast<float>(rng.normal(0.0, 0.01));
      }
      features.descriptors.push_back_floats(desc.data());
    }
    loop::Keyframe kf = loop::make_keyframe(features, online, loop::KeyframeConfig{});
    kf.step = i;
    s.keyframes.push_back(std::move(kf));
  }
  return s;
}

}  // namespace ekfslam::test
