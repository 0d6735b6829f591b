// What the visualization costs, single-threaded:
//   BM_EkfFrStep/record:0|1     an ekf-fr step on the simulated wall (SR4000-sized frames)
//                               without and with the per-feature records of the overlay
//                               (Estimator::set_record_features); counters: the filter
//                               stages (ekf_ms) and the stage the records are built in
//                               (ekf_map_ms), mean per step
//   BM_RenderOverlay/<source>   viz::render_overlay of recorded ekf-fr steps
//   BM_EncodeOverlay/<source>_<fourcc>  cv::VideoWriter::write of those overlays (CPU: of
//                               the whole process, since libx264 encodes in its own threads)
// Sources: wall (176×144, drawn at 3×) always; 7scenes (640×480) when ../shared/data is
// present. Each source is 20 consecutive frames; the render and encode benchmarks cycle
// through their 20 overlays.
//
// Run with `make bench` (Release build).

#include <benchmark/benchmark.h>

#include <opencv2/core/utility.hpp>
#include <opencv2/videoio.hpp>

#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "ekfslam/core/process_memory.hpp"
#include "ekfslam/io/dataset.hpp"
#include "ekfslam/pipeline/run_sequence.hpp"
#include "ekfslam/sim/wall_scene.hpp"
#include "ekfslam/viz/overlay.hpp"
#include "shared_data.hpp"

namespace {

using namespace ekfslam;

constexpr std::size_t kFrames = 20;

std::vector<io::Frame> wall_frames() {
  core::RandomSource rng(0);
  const sim::WallScene wall(rng);
  const camera::PinholeCamera camera(sim::sr4000_nominal_intrinsics());
  std::vector<io::Frame> frames;
  for (const io::StampedPose& pose : sim::wall_trajectory(kFrames)) {
    frames.push_back(wall.render(camera, pose.T_world_cam, pose.timestamp, rng));
  }
  return frames;
}

std::vector<io::Frame> scenes_frames() {
  const std::filesystem::path path = bench::shared_data() / "7scenes_1000";
  std::vector<io::Frame> frames;
  if (std::filesystem::exists(path)) {
    const auto dataset = io::open_dataset(path);
    for (std::size_t i = 0; i < kFrames; ++i) {
      frames.push_back(dataset->frame(i));
    }
  }
  return frames;
}

const std::vector<io::Frame>& frames_of(const std::string& source) {
  static std::map<std::string, std::vector<io::Frame>> cache;
  if (!cache.contains(source)) {
    cache[source] = source == "wall" ? wall_frames() : scenes_frames();
  }
  return cache[source];
}

std::unique_ptr<pipeline::Estimator> ekf_fr(bool record) {
  auto estimator = pipeline::make_estimator("ekf-fr", {}, core::Pose{}, 0);
  estimator->set_record_features(record);
  return estimator;
}

void BM_EkfFrStep(benchmark::State& state) {
  cv::setNumThreads(1);
  const std::vector<io::Frame>& frames = frames_of("wall");
  std::unique_ptr<pipeline::Estimator> estimator;
  std::size_t next = frames.size(), steps = 0;
  double ekf_ms = 0.0, ekf_map_ms = 0.0;
  for (auto _ : state) {
    if (next == frames.size()) {  // a new run: its first frame only starts the map
      state.PauseTiming();
      estimator = ekf_fr(state.range(0) != 0);
      estimator->process(frames[0]);
      next = 1;
      state.ResumeTiming();
    }
    const pipeline::StepResult step = estimator->process(frames[next++]);
    for (const auto& [stage, ms] : step.ms_per_stage) {
      ekf_ms += stage.starts_with("ekf_") ? ms : 0.0;
      ekf_map_ms += stage == "ekf_map" ? ms : 0.0;
    }
    ++steps;
  }
  state.counters["ekf_ms"] = ekf_ms / static_cast<double>(steps);
  state.counters["ekf_map_ms"] = ekf_map_ms / static_cast<double>(steps);
}
BENCHMARK(BM_EkfFrStep)->ArgName("record")->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

struct Overlays {
  std::vector<pipeline::StepResult> steps;
  std::vector<viz::RunTrack> tracks;  ///< the track up to each step
  std::vector<cv::Mat> canvases;
};

const Overlays& overlays_of(const std::string& source) {
  static std::map<std::string, Overlays> cache;
  if (!cache.contains(source)) {
    cv::setNumThreads(1);
    Overlays o;
    const auto estimator = ekf_fr(true);
    viz::RunTrack track;
    for (std::size_t i = 0; i < frames_of(source).size(); ++i) {
      o.steps.push_back(estimator->process(frames_of(source)[i]));
      track.add(o.steps.back());
      o.tracks.push_back(track);
      o.canvases.push_back(viz::render_overlay(i, o.steps.back(), frames_of(source)[i], track, {}));
    }
    cache[source] = std::move(o);
  }
  return cache[source];
}

void BM_RenderOverlay(benchmark::State& state, const char* source) {
  const Overlays& o = overlays_of(source);
  if (o.steps.empty()) {
    state.SkipWithError("shared data not found (set EKFSLAM_DATA_DIR)");
    return;
  }
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(
        viz::render_overlay(i, o.steps[i], frames_of(source)[i], o.tracks[i], {}));
    i = (i + 1) % o.steps.size();
  }
}
BENCHMARK_CAPTURE(BM_RenderOverlay, wall, "wall")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_RenderOverlay, 7scenes, "7scenes")->Unit(benchmark::kMillisecond);

void BM_EncodeOverlay(benchmark::State& state, const char* source, const char* codec) {
  const Overlays& o = overlays_of(source);
  if (o.canvases.empty()) {
    state.SkipWithError("shared data not found (set EKFSLAM_DATA_DIR)");
    return;
  }
  const std::string extension = std::string(codec) == "MJPG" ? ".avi" : ".mp4";
  const std::filesystem::path file =
      std::filesystem::temp_directory_path() / ("ekfslam_bench_viz" + extension);
  cv::VideoWriter video(file.string(), cv::CAP_FFMPEG,
                        cv::VideoWriter::fourcc(codec[0], codec[1], codec[2], codec[3]), 10.0,
                        o.canvases[0].size());
  if (!video.isOpened()) {
    state.SkipWithError("the codec cannot be opened here");
    return;
  }
  std::size_t i = 0;
  for (auto _ : state) {
    video.write(o.canvases[i]);
    i = (i + 1) % o.canvases.size();
  }
  video.release();  // flushes what the encoder still holds (inside the timing of the last)
  std::filesystem::remove(file);
}
BENCHMARK_CAPTURE(BM_EncodeOverlay, wall_mp4v, "wall", "mp4v")
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime();
BENCHMARK_CAPTURE(BM_EncodeOverlay, wall_avc1, "wall", "avc1")
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime();
BENCHMARK_CAPTURE(BM_EncodeOverlay, wall_MJPG, "wall", "MJPG")
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime();
BENCHMARK_CAPTURE(BM_EncodeOverlay, 7scenes_mp4v, "7scenes", "mp4v")
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime();
BENCHMARK_CAPTURE(BM_EncodeOverlay, 7scenes_avc1, "7scenes", "avc1")
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime();

}  // namespace

int main(int argc, char** argv) {
  core::retain_freed_memory();  // as the ekfslam app does
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
