#include "ekfslam/benchmark/consistency_study.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <memory>
#include <mutex>
#include <numeric>
#include <sstream>
#include <tuple>
#include <utility>

#include <nlohmann/json.hpp>

#include "ekfslam/benchmark/parallel_for.hpp"
#include "ekfslam/core/error.hpp"
#include "ekfslam/core/stopwatch.hpp"
#include "ekfslam/eval/error_stats.hpp"
#include "ekfslam/eval/pose_nees.hpp"
#include "ekfslam/io/output_folder.hpp"
#include "ekfslam/pipeline/ekf_slam.hpp"
#include "ekfslam/report/svg_plot.hpp"

namespace ekfslam::benchmark {

namespace fs = std::filesystem;

namespace {

constexpr double kNeesDof = 6.0;  // position + rotation vector

/// What one run gives for one variant.
struct VariantRun {
  std::vector<double> nees;  ///< per step 1 … K
  std::vector<bool> reset;   ///< per step
  std::size_t consistency_resets = 0;
  std::size_t vro_failures = 0;
  std::size_t tested_steps = 0;
  double pass_ratio_sum = 0.0;  ///< over the tested steps
  double min_pass_ratio = 1.0;
  double stable_nis_sum = 0.0;  ///< over every stable feature of every test
  std::size_t stable_nis_count = 0;
  double final_position_error_m = 0.0;
};

struct RunResult {
  std::vector<VariantRun> variants;
  std::size_t keypoints = 0;  ///< summed over frames 1 … K
};

RunResult run_once(const ConsistencyStudyOptions& options, const sim::FeatureScene& scene,
                   const std::vector<ConsistencyVariant>& variants, std::size_t run) {
  const std::uint64_t run_seed = options.seed + run;
  const std::uint64_t estimator_seed = core::splitmix64(run_seed);
  std::vector<std::unique_ptr<pipeline::EkfSlamEstimator>> estimators;
  for (const ConsistencyVariant& v : variants) {
    pipeline::EkfSlamConfig ekf = options.method.ekf;
    ekf.consistency.bounds = v.bounds;
    estimators.push_back(std::make_unique<pipeline::EkfSlamEstimator>(
        options.method.vro, ekf, scene.true_pose(0), estimator_seed, v.with_reset));
  }
  RunResult result;
  result.variants.resize(variants.size());
  for (VariantRun& v : result.variants) {
    v.nees.reserve(options.steps);
    v.reset.reserve(options.steps);
  }
  core::RandomSource noise(run_seed);  // the keypoints' noise, shared by every variant
  for (std::size_t k = 0; k <= options.steps; ++k) {
    frontend::FrameFeatures features = scene.observe(k, noise);
    if (k > 0) {
      result.keypoints += features.keypoints.size();
    }
    const core::Pose truth = scene.true_pose(k);
    for (std::size_t i = 0; i < estimators.size(); ++i) {
      // The last variant takes the features, the others a copy.
      const pipeline::StepResult step =
          i + 1 < estimators.size()
              ? estimators[i]->process_features(scene.timestamp(k), features, scene.camera())
              : estimators[i]->process_features(scene.timestamp(k), std::move(features),
                                                scene.camera());
      if (k == 0) {
        continue;  // the first frame: the known reference pose
      }
      VariantRun& v = result.variants[i];
      v.nees.push_back(eval::pose_nees(step.T_world_cam, *step.pose_covariance, truth));
      const bool reset = step.filter && step.filter->reset;
      v.reset.push_back(reset);
      v.consistency_resets += reset && step.filter->reset_reason == "consistency" ? 1 : 0;
      v.vro_failures += step.odometry_failed() ? 1 : 0;  // as summary.json counts them
      if (step.filter && step.filter->tested) {
        ++v.tested_steps;
        v.pass_ratio_sum += step.filter->pass_ratio;
        v.min_pass_ratio = std::min(v.min_pass_ratio, step.filter->pass_ratio);
        for (const double nis : step.filter->stable_nis) {
          v.stable_nis_sum += nis;
          ++v.stable_nis_count;
        }
      }
      v.final_position_error_m = (step.T_world_cam.t - truth.t).norm();
    }
  }
  return result;
}

VariantConsistency aggregate(const ConsistencyVariant& variant, std::size_t index,
                             const std::vector<RunResult>& runs, double lower, double upper) {
  VariantConsistency out;
  out.variant = variant;
  const std::size_t steps = runs.front().variants[index].nees.size();
  out.mean_nees.assign(steps, 0.0);
  out.resets_per_step.assign(steps, 0);
  double squared_final_error = 0.0;
  double pass_ratio_sum = 0.0, stable_nis_sum = 0.0;
  std::size_t stable_nis_count = 0;
  std::vector<double> all;
  all.reserve(runs.size() * steps);
  for (const RunResult& run : runs) {
    const VariantRun& v = run.variants[index];
    out.nees.push_back(v.nees);
    std::size_t resets = 0;
    for (std::size_t k = 0; k < steps; ++k) {
      out.mean_nees[k] += v.nees[k] / static_cast<double>(runs.size());
      out.resets_per_step[k] += v.reset[k] ? 1 : 0;
      resets += v.reset[k] ? 1 : 0;
      all.push_back(v.nees[k]);
    }
    out.resets_per_run.push_back(resets);
    out.consistency_resets += v.consistency_resets;
    out.vro_failures += v.vro_failures;
    out.tested_steps += v.tested_steps;
    pass_ratio_sum += v.pass_ratio_sum;
    out.min_pass_ratio = std::min(out.min_pass_ratio, v.min_pass_ratio);
    stable_nis_sum += v.stable_nis_sum;
    stable_nis_count += v.stable_nis_count;
    squared_final_error += v.final_position_error_m * v.final_position_error_m;
  }
  std::size_t inside = 0, above = 0, below = 0;
  for (const double m : out.mean_nees) {
    // A NaN counts as outside, above (it is a broken covariance, not an overcautious one).
    if (m > lower && m < upper) {
      ++inside;
    } else if (m <= lower) {
      ++below;
    } else {
      ++above;
    }
    out.average_nees += m / static_cast<double>(steps);
  }
  const double n = static_cast<double>(steps);
  out.fraction_inside = static_cast<double>(inside) / n;
  out.fraction_above = static_cast<double>(above) / n;
  out.fraction_below = static_cast<double>(below) / n;
  out.median_nees = eval::summarize(all).median;
  if (out.tested_steps > 0) {
    out.mean_pass_ratio = pass_ratio_sum / static_cast<double>(out.tested_steps);
  }
  if (stable_nis_count > 0) {
    out.mean_stable_nis = stable_nis_sum / static_cast<double>(stable_nis_count);
  }
  out.final_position_error_m = std::sqrt(squared_final_error / static_cast<double>(runs.size()));
  return out;
}

void write_file(const fs::path& path, const std::string& text) {
  std::ofstream out(path);
  out << text;
  if (!out) {
    throw InputError("cannot write '" + path.string() + "' (give --out a folder you can write)");
  }
}

std::string format(const char* fmt, double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, fmt, value);
  return buffer;
}

std::string nees_csv(const ConsistencyStudy& study) {
  std::ostringstream csv;
  csv << "step,lower_bound,upper_bound";
  for (const VariantConsistency& v : study.variants) {
    csv << ",mean_nees_" << v.variant.name << ",resets_" << v.variant.name;
  }
  csv << '\n';
  const std::size_t steps = study.variants.front().mean_nees.size();
  for (std::size_t k = 0; k < steps; ++k) {
    csv << k + 1 << ',' << format("%.6g", study.lower_bound) << ','
        << format("%.6g", study.upper_bound);
    for (const VariantConsistency& v : study.variants) {
      csv << ',' << format("%.6g", v.mean_nees[k]) << ',' << v.resets_per_step[k];
    }
    csv << '\n';
  }
  return csv.str();
}

std::string summary_csv(const ConsistencyStudy& study) {
  std::ostringstream csv;
  csv << "variant,runs,steps,fraction_inside,fraction_above,fraction_below,average_nees,"
         "median_nees,lower_bound,upper_bound,resets_total,resets_per_run,consistency_resets,"
         "vro_failures,final_position_rmse_m\n";
  for (const VariantConsistency& v : study.variants) {
    csv << v.variant.name << ',' << study.options.runs << ',' << study.options.steps << ','
        << format("%.4f", v.fraction_inside) << ',' << format("%.4f", v.fraction_above) << ','
        << format("%.4f", v.fraction_below) << ',' << format("%.6g", v.average_nees) << ','
        << format("%.6g", v.median_nees) << ',' << format("%.6g", study.lower_bound) << ','
        << format("%.6g", study.upper_bound) << ',' << v.total_resets() << ','
        << format("%.3f", v.resets_per_run_mean()) << ',' << v.consistency_resets << ','
        << v.vro_failures << ',' << format("%.4f", v.final_position_error_m) << '\n';
  }
  return csv.str();
}

/// JSON has no infinity or NaN: such values become null.
nlohmann::json number(double x) {
  return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr);
}

std::string summary_json(const ConsistencyStudy& study) {
  const ConsistencyStudyOptions& o = study.options;
  nlohmann::json j;
  j["runs"] = o.runs;
  j["steps"] = o.steps;
  j["seed"] = o.seed;
  j["noise_scale"] = o.noise_scale;
  j["nees_dof"] = kNeesDof;
  j["bounds"] = {{"probability", 0.95}, {"lower", study.lower_bound}, {"upper", study.upper_bound}};
  j["scene"] = {{"landmarks", o.scene.landmarks},
                {"circle_radius_m", o.scene.circle_radius_m},
                {"step_m", o.scene.step_m},
                {"drawn_pixel_sigma_px", o.scene.noise.pixel_sigma_px},
                {"drawn_range_sigma_base_m", o.scene.noise.range_sigma_base_m},
                {"drawn_range_sigma_ratio", o.scene.noise.range_sigma_ratio},
                {"mean_keypoints_per_frame", study.mean_keypoints}};
  j["wall_s"] = study.wall_s;
  nlohmann::json variants = nlohmann::json::array();
  for (const VariantConsistency& v : study.variants) {
    variants.push_back({{"name", v.variant.name},
                        {"with_reset", v.variant.with_reset},
                        {"consistency_bounds", filter::to_string(v.variant.bounds)},
                        {"fraction_inside", v.fraction_inside},
                        {"fraction_above", v.fraction_above},
                        {"fraction_below", v.fraction_below},
                        {"average_nees", number(v.average_nees)},
                        {"median_nees", number(v.median_nees)},
                        {"resets_total", v.total_resets()},
                        {"resets_per_run_mean", v.resets_per_run_mean()},
                        {"resets_per_run", v.resets_per_run},
                        {"consistency_resets", v.consistency_resets},
                        {"vro_failures", v.vro_failures},
                        {"tested_steps", v.tested_steps},
                        {"mean_pass_ratio", v.mean_pass_ratio},
                        {"min_pass_ratio", v.min_pass_ratio},
                        {"mean_stable_nis", v.mean_stable_nis},
                        {"final_position_rmse_m", number(v.final_position_error_m)}});
  }
  j["variants"] = std::move(variants);
  return j.dump(2) + "\n";
}

std::string nees_svg(const ConsistencyStudy& study) {
  static constexpr const char* kColours[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd"};
  const std::size_t steps = study.variants.front().mean_nees.size();
  report::SvgPlot plot({.title = "Average pose NEES over " + std::to_string(study.options.runs) +
                                 " runs (6 dof), 95 % bounds",
                        .x_label = "step",
                        .y_label = "log10 of the average NEES",
                        .width = 800,
                        .height = 420});
  for (std::size_t i = 0; i < study.variants.size(); ++i) {
    const VariantConsistency& v = study.variants[i];
    std::vector<report::PlotPoint> points;
    points.reserve(steps);
    for (std::size_t k = 0; k < steps; ++k) {
      // A non-finite or non-positive value breaks the line (SvgPlot skips it).
      const double m = v.mean_nees[k];
      points.push_back({static_cast<double>(k + 1), m > 0.0 ? std::log10(m) : std::nan("")});
    }
    plot.add_line(v.variant.name, std::move(points), kColours[i % std::size(kColours)]);
  }
  const double x_end = static_cast<double>(steps);
  plot.add_line("95 % bounds",
                {{1.0, std::log10(study.upper_bound)}, {x_end, std::log10(study.upper_bound)}},
                "#444444", report::LineStyle::dashed);
  plot.add_line("", {{1.0, std::log10(study.lower_bound)}, {x_end, std::log10(study.lower_bound)}},
                "#444444", report::LineStyle::dashed);
  return plot.render() + "\n";
}

}  // namespace

std::vector<ConsistencyVariant> consistency_variants() {
  return {{"ekf", false, filter::ConsistencyBounds::paper},
          {"ekf-fr-paper", true, filter::ConsistencyBounds::paper},
          {"ekf-fr-exact", true, filter::ConsistencyBounds::exact}};
}

void validate(const ConsistencyStudyOptions& options) {
  require_config(options.runs >= 1, "runs", ">= 1", static_cast<double>(options.runs));
  require_config(options.steps >= 1, "steps", ">= 1", static_cast<double>(options.steps));
  require_config(std::isfinite(options.noise_scale) && options.noise_scale > 0.0, "noise_scale",
                 "finite and > 0", options.noise_scale);
  sim::validate(options.scene);
}

std::size_t VariantConsistency::total_resets() const {
  return std::accumulate(resets_per_run.begin(), resets_per_run.end(), std::size_t{0});
}

double VariantConsistency::resets_per_run_mean() const {
  return resets_per_run.empty()
             ? 0.0
             : static_cast<double>(total_resets()) / static_cast<double>(resets_per_run.size());
}

ConsistencyStudy run_consistency_study(const ConsistencyStudyOptions& options,
                                       const ConsistencyProgress& progress) {
  validate(options);
  const core::TimePoint start = core::now();
  ConsistencyStudy study;
  study.options = options;
  camera::PointNoiseConfig& noise = study.options.scene.noise;
  noise = options.method.vro.features.point_noise;
  noise.pixel_sigma_px *= options.noise_scale;
  noise.range_sigma_base_m *= options.noise_scale;
  noise.range_sigma_ratio *= options.noise_scale;
  const sim::FeatureScene scene(study.options.scene);
  const std::vector<ConsistencyVariant> variants = consistency_variants();
  // Fails early, on this thread, for an invalid estimator configuration.
  pipeline::EkfSlamEstimator check(options.method.vro, options.method.ekf, core::Pose{}, 0, true);

  std::vector<RunResult> runs(options.runs);
  std::mutex progress_mutex;
  std::size_t finished = 0;
  parallel_for(options.runs, options.workers, [&](std::size_t r) {
    runs[r] = run_once(study.options, scene, variants, r);
    const std::lock_guard<std::mutex> lock(progress_mutex);
    ++finished;
    if (progress) {
      progress(finished, options.runs);
    }
  });

  std::tie(study.lower_bound, study.upper_bound) =
      eval::average_chi_square_bounds(kNeesDof, static_cast<double>(options.runs));
  std::size_t keypoints = 0;
  for (const RunResult& run : runs) {
    keypoints += run.keypoints;
  }
  study.mean_keypoints =
      static_cast<double>(keypoints) / static_cast<double>(options.runs * options.steps);
  for (std::size_t i = 0; i < variants.size(); ++i) {
    study.variants.push_back(aggregate(variants[i], i, runs, study.lower_bound, study.upper_bound));
  }
  study.wall_s = core::ms_since(start) / 1000.0;
  return study;
}

std::vector<fs::path> write_consistency_study(const ConsistencyStudy& study,
                                              const fs::path& out_dir) {
  io::create_output_folder(out_dir);
  const std::vector<std::pair<fs::path, std::string>> files = {
      {out_dir / "nees.csv", nees_csv(study)},
      {out_dir / "summary.csv", summary_csv(study)},
      {out_dir / "summary.json", summary_json(study)},
      {out_dir / "nees.svg", nees_svg(study)},
  };
  std::vector<fs::path> written;
  for (const auto& [path, text] : files) {
    write_file(path, text);
    written.push_back(path);
  }
  return written;
}

std::string consistency_table(const ConsistencyStudy& study) {
  std::string table;
  char line[256];
  std::snprintf(line, sizeof line,
                "%zu runs x %zu steps, %.0f keypoints/frame, noise %.3g x the filter's model; 95 "
                "%% bounds of the average NEES (6 dof): [%.3f, %.3f]\n\n",
                study.options.runs, study.options.steps, study.mean_keypoints,
                study.options.noise_scale, study.lower_bound, study.upper_bound);
  table += line;
  std::snprintf(line, sizeof line, "%-14s %7s %7s %7s %10s %8s %7s %10s %10s %8s %10s\n", "variant",
                "inside", "above", "below", "mean NEES", "median", "resets", "resets/run",
                "pass ratio", "mean NIS", "final err");
  table += line;
  for (const VariantConsistency& v : study.variants) {
    const bool tested = v.tested_steps > 0;  // ekf runs no test
    std::snprintf(line, sizeof line,
                  "%-14s %6.1f%% %6.1f%% %6.1f%% %10.3g %8.3g %7zu %10.2f %10s %8s %8.3f m\n",
                  v.variant.name.c_str(), 100.0 * v.fraction_inside, 100.0 * v.fraction_above,
                  100.0 * v.fraction_below, v.average_nees, v.median_nees, v.total_resets(),
                  v.resets_per_run_mean(), tested ? format("%.3f", v.mean_pass_ratio).c_str() : "-",
                  tested ? format("%.3f", v.mean_stable_nis).c_str() : "-",
                  v.final_position_error_m);
    table += line;
  }
  return table;
}

}  // namespace ekfslam::benchmark
