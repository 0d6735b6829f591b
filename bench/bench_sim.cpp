// The simulator's rendering speed: one SR4000 frame (176×144: ray casting through the
// distorted camera, amplitude, range and confidence with their noise, blur, mixed pixels)
// of a paper scenario, single-threaded, at poses along the scenario's loop. The scene is
// built once, outside the timing. Issue target: ≥ 200 frames/s on one core.
//
// Run with `make bench` (Release build).

#include <benchmark/benchmark.h>

#include <string>

#include "ekfslam/sim/loop_renderer.hpp"

namespace {

using namespace ekfslam;

void BM_RenderFrame(benchmark::State& state, const std::string& scenario_name) {
  const sim::LoopRenderer renderer(sim::find_scenario(scenario_name), {});
  std::size_t k = 0;
  for (auto _ : state) {
    io::Frame frame = renderer.render(k);
    benchmark::DoNotOptimize(frame.range.data);
    k += 7;  // a different view each time (past the loop's end: the next laps)
  }
  state.counters["frames_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

BENCHMARK_CAPTURE(BM_RenderFrame, indoor7, "paper-indoor-7")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_RenderFrame, outdoor3, "paper-outdoor-3")->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
