// Micro-benchmark of loop closure's cost per keyframe as the run grows lap after lap: 150
// places whose keyframes keep their keypoints, then N keyframes that do not (revisits release
// theirs), and the pass over the chain for a new keyframe (LoopClosure::reachable_keyframes).
// Run with `make bench` (Release build); docs/loop_closure.md, "Compact records".

#include <benchmark/benchmark.h>

#include <cmath>
#include <cstddef>

#include "ekfslam/loop/loop_closure.hpp"

namespace {

using namespace ekfslam;

/// The keyframe k of a circle of radius 2 m, 0.1 m apart. A place keeps one point and no
/// descriptor (a candidate, rejected at once for too few matches: what is timed is the pass
/// over the chain); a revisit keeps none (released).
loop::Keyframe circle_keyframe(std::size_t k, bool place) {
  loop::Keyframe kf;
  const double a = 0.05 * static_cast<double>(k);
  kf.T_world_cam.t = Vec3(2.0 * std::cos(a), 0.0, 2.0 * std::sin(a));
  kf.step = 4 * k;
  if (place) {
    kf.p_cam.emplace_back(0.0f, 0.0f, 1.0f);
  }
  return kf;
}

constexpr std::size_t kPlaces = 150;

void BM_AddKeyframeAfter(benchmark::State& state) {
  const auto earlier = static_cast<std::size_t>(state.range(0));
  loop::LoopClosure loop(loop::LoopClosureConfig{}, 1);
  const Mat6 C = 1e-6 * Mat6::Identity();
  std::size_t k = 0;
  for (; k < earlier; ++k) {
    static_cast<void>(loop.add_keyframe(circle_keyframe(k, k < kPlaces), C));
  }
  for (auto _ : state) {
    benchmark::DoNotOptimize(loop.add_keyframe(circle_keyframe(k++, false), C));
  }
  state.counters["keyframes"] = static_cast<double>(loop.keyframe_count());
}
BENCHMARK(BM_AddKeyframeAfter)
    ->Arg(1000)
    ->Arg(5000)
    ->Iterations(500)
    ->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
