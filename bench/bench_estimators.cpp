// Whole estimator steps, single-threaded: `vro`, `ekf` and `ekf-fr` (built by
// pipeline::make_estimator, as `ekfslam run` builds them) with SIFT and with ORB over a
// stretch of consecutive frames:
//   176x144/...  the first 100 frames of paper-indoor-7, rendered in memory once, outside
//                the timing
//   640x480/...  the first 100 frames of ../shared/data/7scenes_1000, when present
// An iteration is one step. At the end of the stretch a new estimator starts again at its
// first frame, outside the timing (the first frame only starts the estimator).
// Counters: <stage>_ms, the estimator's own time per stage (its ms_per_stage, as in
// log.jsonl: wall time), mean per step; map_size, mean features in the filter (EKF
// methods); frames_per_s, steps per second of CPU time.
// Issue 8 targets for ekf-fr on one core: ≥ 100 frames/s at 176×144 with SIFT, ≥ 15 at
// 640×480 with SIFT and ≥ 30 with ORB.
//
// Run with `make bench` (Release build). `bench_estimators --config=FILE` times the
// configuration of an `ekfslam run --config FILE` instead of the defaults (its method
// section; the feature type stays the benchmark's).

#include <benchmark/benchmark.h>

#include <opencv2/core/utility.hpp>

#include <cstdio>
#include <exception>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "ekfslam/config/config.hpp"
#include "ekfslam/core/process_memory.hpp"
#include "ekfslam/io/dataset.hpp"
#include "ekfslam/pipeline/run_sequence.hpp"
#include "ekfslam/sim/loop_renderer.hpp"
#include "shared_data.hpp"

namespace {

using namespace ekfslam;

constexpr std::size_t kFrames = 100;

/// The method configuration every benchmark starts from (--config=FILE, or the defaults).
pipeline::MethodConfig& base_config() {
  static pipeline::MethodConfig config;
  return config;
}

struct Stretch {
  std::vector<io::Frame> frames;
  core::Pose T_world_cam0;  ///< the first frame's true pose, as `ekfslam run` starts from
};

std::optional<Stretch> indoor7_stretch() {
  const sim::LoopRenderer renderer(sim::find_scenario("paper-indoor-7"), {});
  Stretch stretch{{}, renderer.pose(0).T_world_cam};
  for (std::size_t k = 0; k < kFrames; ++k) {
    stretch.frames.push_back(renderer.render(k));
  }
  return stretch;
}

std::optional<Stretch> scenes_stretch() {
  const std::filesystem::path path = bench::shared_data() / "7scenes_1000";
  if (!std::filesystem::exists(path)) {
    return std::nullopt;
  }
  const auto dataset = io::open_dataset(path);
  Stretch stretch{{}, pipeline::initial_pose(*dataset, 0, pipeline::PipelineConfig{})};
  for (std::size_t k = 0; k < kFrames && k < dataset->size(); ++k) {
    stretch.frames.push_back(dataset->frame(k));
  }
  return stretch;
}

const std::optional<Stretch>& stretch_of(const std::string& source) {
  static std::map<std::string, std::optional<Stretch>> cache;
  if (!cache.contains(source)) {
    cache[source] = source == "indoor7" ? indoor7_stretch() : scenes_stretch();
  }
  return cache[source];
}

void BM_EstimatorStep(benchmark::State& state, const std::string& source, const std::string& method,
                      frontend::FeatureType features) {
  const std::optional<Stretch>& stretch = stretch_of(source);
  if (!stretch) {
    state.SkipWithError("shared data not found (set EKFSLAM_DATA_DIR)");
    return;
  }
  cv::setNumThreads(1);
  pipeline::MethodConfig config = base_config();
  config.vro.features.type = features;
  const std::vector<io::Frame>& frames = stretch->frames;
  std::unique_ptr<pipeline::Estimator> estimator;
  std::size_t next = frames.size(), seed = 0;
  std::map<std::string, double> stage_ms;
  double map_size = 0.0;
  for (auto _ : state) {
    if (next == frames.size()) {
      state.PauseTiming();
      estimator = pipeline::make_estimator(method, config, stretch->T_world_cam0, seed++);
      estimator->process(frames[0]);
      next = 1;
      state.ResumeTiming();
    }
    const pipeline::StepResult step = estimator->process(frames[next++]);
    for (const auto& [stage, ms] : step.ms_per_stage) {
      stage_ms[stage] += ms;
    }
    map_size += step.filter ? static_cast<double>(step.filter->map_size) : 0.0;
  }
  for (const auto& [stage, ms] : stage_ms) {
    state.counters[stage + "_ms"] = benchmark::Counter(ms, benchmark::Counter::kAvgIterations);
  }
  if (map_size > 0.0) {
    state.counters["map_size"] = benchmark::Counter(map_size, benchmark::Counter::kAvgIterations);
  }
  state.counters["frames_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

void register_benchmarks() {
  const std::vector<std::pair<std::string, std::string>> sources = {{"176x144", "indoor7"},
                                                                    {"640x480", "7scenes"}};
  const std::vector<std::pair<std::string, frontend::FeatureType>> feature_types = {
      {"sift", frontend::FeatureType::sift}, {"orb", frontend::FeatureType::orb}};
  for (const auto& [resolution, source] : sources) {
    for (const std::string method : {"vro", "ekf", "ekf-fr"}) {
      for (const auto& [feature_name, type] : feature_types) {
        const std::string name =
            "BM_EstimatorStep/" + resolution + "/" + method + "/" + feature_name;
        benchmark::RegisterBenchmark(name.c_str(), BM_EstimatorStep, source, method, type)
            ->Unit(benchmark::kMillisecond);
      }
    }
  }
}

/// Takes --config=FILE out of argv (Google Benchmark rejects flags it does not know).
bool take_config_flag(int& argc, char** argv) {
  const std::string flag = "--config=";
  int kept = 1;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg.rfind(flag, 0) != 0) {
      argv[kept++] = argv[i];
      continue;
    }
    try {
      base_config() = config::load_config(arg.substr(flag.size())).method;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "bench_estimators: %s\n", e.what());
      return false;
    }
  }
  argc = kept;
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  core::retain_freed_memory();  // as the ekfslam app does
  if (!take_config_flag(argc, argv)) {
    return 2;
  }
  register_benchmarks();
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
