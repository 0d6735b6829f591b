#pragma once
// Synthetic filter processes for the tests of loop closure: landmarks with descriptors, a
// sequence of true anchors, the online anchors a drifting ekf-fr would report, and for each
// process the map it would hand over at its reset (pipeline/filter_process.hpp).

#include <algorithm>
#include <cmath>
#include <vector>

#include "ekfslam/core/pose.hpp"
#include "ekfslam/core/quaternion.hpp"
#include "ekfslam/core/random.hpp"
#include "ekfslam/frontend/features.hpp"
#include "ekfslam/pipeline/filter_process.hpp"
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

struct ProcessSequence {
  std::vector<core::Pose> true_anchors;
  std::vector<core::Pose> online_anchors;      ///< dead reckoning of noisy links
  std::vector<pipeline::FilterProcess> ended;  ///< ended[i]: process i at its reset
};

/// Processes anchored at `true_anchors`; link i → i+1 measured with noise (σ_t, σ_r); each
/// process's map: the (at most 50) landmarks nearest its true anchor within `view_m`, seen
/// with 1 cm noise, in the online frame.
inline ProcessSequence process_sequence(const std::vector<core::Pose>& true_anchors,
                                        const Landmarks& landmarks, double sigma_t, double sigma_r,
                                        double view_m, core::RandomSource& rng) {
  ProcessSequence s;
  s.true_anchors = true_anchors;
  s.online_anchors.push_back(true_anchors.front());
  for (std::size_t i = 1; i < true_anchors.size(); ++i) {
    const core::Pose T = core::compose(core::inverse(true_anchors[i - 1]), true_anchors[i]);
    s.online_anchors.push_back(
        core::compose(s.online_anchors.back(), noisy_relative_pose(T, sigma_t, sigma_r, rng)));
  }
  for (std::size_t i = 0; i + 1 < true_anchors.size(); ++i) {
    pipeline::FilterProcess p;
    p.T_world_anchor = s.online_anchors[i];
    p.T_world_cam = s.online_anchors[i + 1];
    p.pose_covariance = pose_covariance_7(p.T_world_cam.q, sigma_t, sigma_r);
    p.descriptors = frontend::Descriptors(frontend::DescriptorKind::float_l2, kDescriptorDimension);
    std::vector<std::pair<double, std::size_t>> near;
    for (std::size_t k = 0; k < landmarks.p_world.size(); ++k) {
      const double d = (landmarks.p_world[k] - true_anchors[i].t).norm();
      if (d < view_m) {
        near.push_back({d, k});
      }
    }
    std::sort(near.begin(), near.end());
    near.resize(std::min<std::size_t>(near.size(), 50));
    const core::Pose T_anchor_world = core::inverse(true_anchors[i]);
    for (const auto& [d, k] : near) {
      const Vec3 p_anchor = T_anchor_world.transform(landmarks.p_world[k]) + rng.normal_vec3(0.01);
      p.features.push_back({k, p.T_world_anchor.transform(p_anchor), 1e-4 * Mat3::Identity()});
      std::vector<float> desc = landmarks.descriptors[k];
      for (float& v : desc) {
        v += static_cast<float>(rng.normal(0.0, 0.01));
      }
      p.descriptors.push_back_floats(desc.data());
    }
    s.ended.push_back(p);
  }
  return s;
}

}  // namespace ekfslam::test
