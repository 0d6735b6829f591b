#pragma once
// The Monte-Carlo consistency study (`ekfslam consistency`, SPEC §9): N runs of the real
// estimators on the feature-level simulation (sim/feature_simulation.hpp: known truth,
// perfect association), the pose NEES of every step averaged over the runs against its
// two-sided 95 % χ² bounds, for `ekf` and for `ekf-fr` with the `paper` and the `exact`
// bounds of its consistency test (SPEC §5).
//
// Run r draws its keypoint noise from seed + r and gives every variant the same frames and
// the same estimator seed (splitmix64(seed + r)), so that the variants are compared on
// identical data. Runs go to parallel workers; the results do not depend on their number.

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "ekfslam/filter/consistency_monitor.hpp"
#include "ekfslam/pipeline/pipeline_config.hpp"
#include "ekfslam/sim/feature_simulation.hpp"

namespace ekfslam::benchmark {

/// One estimator configuration of the study.
struct ConsistencyVariant {
  std::string name;         ///< "ekf", "ekf-fr-paper", "ekf-fr-exact"
  bool with_reset = false;  ///< ekf-fr
  filter::ConsistencyBounds bounds = filter::ConsistencyBounds::paper;
};

/// ekf, ekf-fr with paper bounds, ekf-fr with exact bounds.
std::vector<ConsistencyVariant> consistency_variants();

struct ConsistencyStudyOptions {
  std::size_t runs = 50;
  std::size_t steps = 300;  ///< steps after the first frame (frames 0 … steps)
  std::uint64_t seed = 0;   ///< run r uses seed + r
  std::size_t workers = 2;  ///< parallel runs
  /// The keypoints' pixel and range σ are the filter's model times this: 1 draws exactly
  /// the noise the filter is told; > 1 makes the filter overconfident (a model mismatch the
  /// consistency test should detect), < 1 overcautious.
  double noise_scale = 1.0;
  /// The estimators' configuration; consistency.bounds is set per variant. The keypoints'
  /// noise is drawn from its vro.features.point_noise (the model the filter is told), which
  /// replaces scene.noise (scaled by noise_scale).
  pipeline::MethodConfig method;
  sim::FeatureSceneConfig scene;
};

/// Throws ConfigError for runs or steps of 0, a noise_scale that is not > 0, or an invalid
/// scene.
void validate(const ConsistencyStudyOptions& options);

struct VariantConsistency {
  ConsistencyVariant variant;
  /// nees[r][k − 1]: the pose NEES of run r after step k (6 minimal coordinates).
  std::vector<std::vector<double>> nees;
  std::vector<double> mean_nees;             ///< per step: the average over the runs
  std::vector<std::size_t> resets_per_step;  ///< per step: runs that reset at it
  std::vector<std::size_t> resets_per_run;   ///< per run: its resets (any reason)
  std::size_t consistency_resets = 0;        ///< resets by the consistency test (all runs)
  std::size_t vro_failures = 0;  ///< steps whose VRO failed, repeated frames apart (all runs)
  std::size_t tested_steps = 0;  ///< steps with stable features (all runs)
  double mean_pass_ratio = 1.0;  ///< of the consistency test, over the tested steps
  double min_pass_ratio = 1.0;   ///< the lowest of one step
  double mean_stable_nis = 0.0;  ///< the stable features' time-averaged NIS, all tests
  double fraction_inside = 0.0;  ///< of the steps, mean NEES inside the bounds
  double fraction_above = 0.0;   ///< above the upper bound
  double fraction_below = 0.0;   ///< below the lower bound
  double average_nees = 0.0;     ///< mean of mean_nees over the steps
  double median_nees = 0.0;      ///< median of every run's NEES at every step
  double final_position_error_m = 0.0;  ///< RMS over the runs, at the last step
  std::size_t total_resets() const;
  double resets_per_run_mean() const;
};

struct ConsistencyStudy {
  ConsistencyStudyOptions options;
  double lower_bound = 0.0;     ///< χ²_{6N}(0.025) / N
  double upper_bound = 0.0;     ///< χ²_{6N}(0.975) / N
  double mean_keypoints = 0.0;  ///< per frame, over every run's frames 1 … steps
  std::vector<VariantConsistency> variants;
  double wall_s = 0.0;
};

/// Called after each run (from one thread at a time): runs finished, runs in all.
using ConsistencyProgress = std::function<void(std::size_t finished, std::size_t total)>;

/// Runs the study (validates the options; ConfigError from the estimators' configuration).
ConsistencyStudy run_consistency_study(const ConsistencyStudyOptions& options,
                                       const ConsistencyProgress& progress = {});

/// Writes out_dir/nees.csv (per step: the bounds and every variant's mean NEES and resets),
/// summary.csv and summary.json (per variant) and nees.svg (mean NEES per step, log scale,
/// with the bounds); returns the files. Throws InputError when out_dir cannot be created or
/// a file cannot be written.
std::vector<std::filesystem::path> write_consistency_study(const ConsistencyStudy& study,
                                                           const std::filesystem::path& out_dir);

/// A short plain-text table of the per-variant figures (for the terminal).
std::string consistency_table(const ConsistencyStudy& study);

}  // namespace ekfslam::benchmark
