#pragma once
// Least-squares rigid transform between two 3-D point sets (Horn / Umeyama by SVD,
// rotation and translation, no scale), optionally weighted.

#include <optional>
#include <span>

#include "ekfslam/core/pose.hpp"

namespace ekfslam::core {

/// T minimizing Σ wᵢ |dstᵢ − T(srcᵢ)|², i.e. T = T_dst_src.
/// `weights` is empty (all 1) or holds one non-negative weight per pair.
/// Returns std::nullopt on degenerate input: sizes that differ, fewer than 3 pairs
/// (with positive weight), non-finite values, or points that are (nearly) collinear
/// or coincident in either set.
std::optional<Pose> fit_rigid_transform(std::span<const Vec3> src, std::span<const Vec3> dst,
                                        std::span<const double> weights = {});

}  // namespace ekfslam::core
