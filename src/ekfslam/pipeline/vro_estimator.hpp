#pragma once
// `vro`: dead reckoning with visual-range odometry (SPEC §2, §7):
// r_k = r_{k−1} + R(q_{k−1}) Δr,  q_k = q_{k−1} ⊗ Δq, and its covariance
// P_k = F P_{k−1} Fᵀ + G Q_k Gᵀ from the first pose (taken as exact).

#include <cstdint>

#include "ekfslam/core/random.hpp"
#include "ekfslam/frontend/visual_range_odometry.hpp"
#include "ekfslam/pipeline/estimator.hpp"

namespace ekfslam::pipeline {

class VroEstimator : public Estimator {
 public:
  /// `T_world_cam0` is the pose of the first frame; `seed` seeds RANSAC and the bootstrap.
  VroEstimator(const frontend::VroConfig& config, const core::Pose& T_world_cam0,
               std::uint64_t seed);

  std::string name() const override { return "vro"; }
  StepResult process(const io::Frame& frame) override;

 private:
  frontend::VisualRangeOdometry vro_;
  core::RandomSource rng_;
  core::Pose T_world_cam_;
  Mat7 P_ = Mat7::Zero();
};

}  // namespace ekfslam::pipeline
