// Micro-benchmarks of the math every filter step calls many times.
// Run with `make bench` (Release build).

#include <benchmark/benchmark.h>

#include <vector>

#include "ekfslam/camera/pinhole_camera.hpp"
#include "ekfslam/core/quaternion.hpp"
#include "ekfslam/core/random.hpp"
#include "ekfslam/core/rigid_fit.hpp"

namespace {

using namespace ekfslam;

void BM_RotateWithJacobians(benchmark::State& state) {
  core::RandomSource rng(1);
  const Quat q = core::quat_from_rotation_vector(rng.normal_vec3(0.5));
  const Vec3 v = rng.normal_vec3(2.0);
  Mat34 J_q;
  Mat3 J_v;
  for (auto _ : state) {
    benchmark::DoNotOptimize(core::rotate_inverse(q, v, &J_q, &J_v));
    benchmark::DoNotOptimize(J_q);
  }
}
BENCHMARK(BM_RotateWithJacobians);

void BM_RigidFit(benchmark::State& state) {
  core::RandomSource rng(2);
  const auto n = static_cast<std::size_t>(state.range(0));
  core::Pose T;
  T.q = core::quat_from_rotation_vector(Vec3(0.05, -0.02, 0.01));
  T.t = Vec3(0.03, 0.0, 0.05);
  std::vector<Vec3> src, dst;
  for (std::size_t i = 0; i < n; ++i) {
    src.push_back(rng.normal_vec3(1.0) + Vec3(0, 0, 3));
    dst.push_back(T.transform(src.back()) + rng.normal_vec3(0.01));
  }
  for (auto _ : state) {
    benchmark::DoNotOptimize(core::fit_rigid_transform(src, dst));
  }
}
BENCHMARK(BM_RigidFit)->Arg(3)->Arg(100);

// An SR4000-like camera with a strong radial distortion.
camera::PinholeCamera sr4000_like_camera() {
  camera::CameraIntrinsics K;
  K.width = 176;
  K.height = 144;
  K.fx = 222.9;
  K.fy = 225.8;
  K.cx = 87.5;
  K.cy = 71.5;
  K.k1 = -0.28;
  K.k2 = 0.07;
  return camera::PinholeCamera(K);
}

void BM_ProjectWithJacobian(benchmark::State& state) {
  const camera::PinholeCamera cam = sr4000_like_camera();
  const Vec3 p(0.3, -0.2, 2.0);
  Mat23 J;
  for (auto _ : state) {
    benchmark::DoNotOptimize(cam.project(p, &J));
    benchmark::DoNotOptimize(J);
  }
}
BENCHMARK(BM_ProjectWithJacobian);

void BM_BackProject(benchmark::State& state) {
  const camera::PinholeCamera cam = sr4000_like_camera();
  for (auto _ : state) {
    benchmark::DoNotOptimize(cam.back_project(Vec2(10.0, 12.0), 2.0, camera::RangeType::radial));
  }
}
BENCHMARK(BM_BackProject);

}  // namespace

BENCHMARK_MAIN();
