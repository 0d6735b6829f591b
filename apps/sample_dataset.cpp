// ekfslam-sample-dataset OUT_DIR [--frames N] [--seed S]
//
// Writes a small ToF-folder dataset with ground truth: an SR4000-sized camera sliding and
// turning slowly in front of a textured wall. The build runs it so that `make demo` has
// data on a fresh machine; the full simulator (sim/) replaces it.

#include <CLI/CLI.hpp>
#include <cmath>
#include <iostream>
#include <numbers>
#include <vector>

#include "ekfslam/core/error.hpp"
#include "ekfslam/core/quaternion.hpp"
#include "ekfslam/core/random.hpp"
#include "ekfslam/io/tof_folder_writer.hpp"

namespace {

using namespace ekfslam;

constexpr double kWallZ = 2.5;  // the wall is the plane z = 2.5 m of the world frame

// A multi-scale albedo in [0.2, 1] on the wall plane: a sum of randomly oriented waves.
class WallTexture {
 public:
  explicit WallTexture(core::RandomSource& rng) {
    for (int i = 0; i < 24; ++i) {
      const double wavelength = 0.04 * std::pow(1.35, i % 12);  // 4 cm .. 1 m
      const double angle = rng.uniform(0.0, std::numbers::pi);
      waves_.push_back({2.0 * std::numbers::pi / wavelength * std::cos(angle),
                        2.0 * std::numbers::pi / wavelength * std::sin(angle),
                        rng.uniform(0.0, 2.0 * std::numbers::pi)});
    }
  }
  double albedo(double x, double y) const {
    double s = 0.0;
    for (const Wave& w : waves_) {
      s += std::sin(w.kx * x + w.ky * y + w.phase);
    }
    return 0.6 + 0.4 * std::tanh(s / std::sqrt(static_cast<double>(waves_.size())));
  }

 private:
  struct Wave {
    double kx, ky, phase;
  };
  std::vector<Wave> waves_;
};

camera::CameraIntrinsics sr4000_intrinsics() {
  camera::CameraIntrinsics K;
  K.width = 176;
  K.height = 144;
  // 43.6° × 34.6° field of view
  K.fx = 0.5 * K.width / std::tan(0.5 * 43.6 * std::numbers::pi / 180.0);
  K.fy = 0.5 * K.height / std::tan(0.5 * 34.6 * std::numbers::pi / 180.0);
  K.cx = 0.5 * (K.width - 1);
  K.cy = 0.5 * (K.height - 1);
  return K;
}

io::Frame render(const camera::PinholeCamera& cam, const core::Pose& T_world_cam,
                 const WallTexture& wall, core::RandomSource& rng, double timestamp) {
  const int w = cam.width(), h = cam.height();
  io::Frame frame(cam);
  frame.timestamp = timestamp;
  frame.range_type = camera::RangeType::radial;
  frame.intensity = cv::Mat(h, w, CV_16UC1, cv::Scalar(0));
  frame.range = cv::Mat(h, w, CV_32FC1, cv::Scalar(0));
  frame.confidence = cv::Mat(h, w, CV_32FC1, cv::Scalar(0));
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      const auto ray_cam = cam.back_project(Vec2(u, v), 1.0, camera::RangeType::radial);
      if (!ray_cam) {
        continue;
      }
      const Vec3 dir = T_world_cam.rotation() * *ray_cam;  // unit ray in the world
      if (dir.z() <= 1e-6) {
        continue;
      }
      const double range = (kWallZ - T_world_cam.t.z()) / dir.z();
      const Vec3 hit = T_world_cam.t + range * dir;
      const double amplitude = 2000.0 * wall.albedo(hit.x(), hit.y()) * dir.z() / (range * range);
      const double sigma = 0.004 * 1000.0 / std::max(amplitude, 50.0);  // noisier when dark
      frame.intensity.at<std::uint16_t>(v, u) =
          static_cast<std::uint16_t>(std::clamp(amplitude + rng.normal(0.0, 3.0), 0.0, 65535.0));
      frame.range.at<float>(v, u) = static_cast<float>(range + rng.normal(0.0, sigma));
      frame.confidence.at<float>(v, u) = static_cast<float>(std::min(amplitude / 400.0, 7.0));
    }
  }
  return frame;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Write the small sample ToF dataset (textured wall, known trajectory)"};
  std::string out;
  int frames = 20;
  std::uint64_t seed = 0;
  app.add_option("out", out, "Output folder (must not exist or be empty)")->required();
  app.add_option("--frames", frames, "Number of frames")->check(CLI::Range(2, 10000));
  app.add_option("--seed", seed, "Seed of the texture and the sensor noise");
  CLI11_PARSE(app, argc, argv);

  try {
    core::RandomSource rng(seed);
    const WallTexture wall(rng);
    const camera::PinholeCamera cam(sr4000_intrinsics());
    io::TofFolderWriter writer(out, cam.intrinsics(), camera::RangeType::radial);
    io::Trajectory truth;
    constexpr double kFps = 10.0;
    for (int k = 0; k < frames; ++k) {
      const double t = k / kFps;
      core::Pose T;  // slide right at 0.2 m/s, approach, and pan slowly
      T.t = Vec3(0.2 * t, 0.02 * std::sin(t), 0.1 * t);
      T.q = core::quat_from_rotation_vector(Vec3(0.02 * std::sin(0.5 * t), 0.05 * t, 0.0));
      writer.add(render(cam, T, wall, rng, t));
      truth.push_back({t, T});
    }
    writer.write_ground_truth(truth);
    std::cout << "wrote " << frames << " frames to " << out << "\n";
  } catch (const ekfslam::Error& e) {
    std::cerr << "ekfslam-sample-dataset: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
