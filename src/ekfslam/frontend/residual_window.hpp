#pragma once
// The robust noise variance of the last N squared residuals (beyond the paper; docs/method.md,
// "Noise that matches the sensor"): the online pixel σ (keypoint_noise.hpp) and range σ
// (range_noise.hpp) estimates share it.
//
// Each residual r² of a right match is v · χ²(dof); wrong matches are scattered far wider.
// v is taken from the window's median (χ²(dof)'s median), then refined by the mean of the
// residuals below χ²(dof)(0.99) · v over that truncated χ²'s mean, dof · F_{dof+2}(g) / 0.99 =
// dof · (0.99 − 2 f_{dof+2}(g)) / 0.99, until it settles.

#include <cstddef>
#include <optional>
#include <span>
#include <vector>

namespace ekfslam::frontend {

class ResidualWindow {
 public:
  /// `capacity` ≥ 1 residuals, each v · χ²(dof) for a right match (dof > 0).
  /// std::invalid_argument otherwise.
  ResidualWindow(std::size_t capacity, double dof);

  /// Appends the finite residuals (non-finite ones are ignored), overwriting the oldest once
  /// the window is full.
  void add(std::span<const double> residuals_sq);
  /// Residuals in the window.
  std::size_t size() const { return window_.size(); }
  /// The robust v; 0 for an empty window.
  double variance();
  /// add(), then the robust v once the window holds at least `min_residuals`.
  std::optional<double> add_and_estimate(std::span<const double> residuals_sq,
                                         std::size_t min_residuals);

 private:
  std::size_t capacity_;
  double median_;               ///< χ²(dof)'s median
  double gate_;                 ///< its 99 % quantile
  double truncated_mean_;       ///< E[χ²(dof) | χ²(dof) < gate_]
  std::vector<double> window_;  ///< a ring buffer of at most capacity_ residuals
  std::size_t next_ = 0;        ///< where the next one goes once the buffer is full
  std::vector<double> scratch_;
};

}  // namespace ekfslam::frontend
