// ekfslam-sample-dataset OUT_DIR [--frames N] [--seed S]
//
// Writes a small ToF-folder dataset with ground truth: an SR4000-sized camera sliding and
// turning slowly in front of a textured wall (sim::WallScene). The build runs it so that
// `make demo` has data on a fresh machine.

#include <CLI/CLI.hpp>
#include <iostream>

#include "ekfslam/core/error.hpp"
#include "ekfslam/core/random.hpp"
#include "ekfslam/io/tof_folder_writer.hpp"
#include "ekfslam/sim/wall_scene.hpp"

int main(int argc, char** argv) {
  using namespace ekfslam;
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
    const sim::WallScene wall(rng);
    const camera::PinholeCamera cam(sim::sr4000_nominal_intrinsics());
    io::TofFolderWriter writer(out, cam.intrinsics(), camera::RangeType::radial);
    const io::Trajectory truth = sim::wall_trajectory(frames);
    for (const io::StampedPose& pose : truth) {
      writer.add(wall.render(cam, pose.T_world_cam, pose.timestamp, rng));
    }
    writer.write_ground_truth(truth);
    std::cout << "wrote " << frames << " frames to " << out << "\n";
  } catch (const ekfslam::Error& e) {
    std::cerr << "ekfslam-sample-dataset: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
