// A minimal driver: reads the frames of a dataset folder with ekfslam's readers, hands
// their buffers to ekfslam::Slam as a camera driver would, and prints one pose per frame.
//
//   run_dataset DATASET [FRAMES] [CONFIG.yaml]

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include <ekfslam/ekfslam.hpp>
#include <ekfslam/io/dataset.hpp>

namespace {

// The view of a single-channel image of a frame.
ekfslam::ImageView view_of(const cv::Mat& image) {
  const ekfslam::PixelFormat format = image.depth() == CV_8U    ? ekfslam::PixelFormat::u8
                                      : image.depth() == CV_16U ? ekfslam::PixelFormat::u16
                                                                : ekfslam::PixelFormat::f32;
  return {image.empty() ? nullptr : image.data, image.cols, image.rows, format, image.step[0]};
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s DATASET [FRAMES] [CONFIG.yaml]\n", argv[0]);
    return 2;
  }
  try {
    const auto dataset = ekfslam::io::open_dataset(argv[1]);
    const std::size_t frames =
        argc > 2 ? std::min<std::size_t>(std::stoul(argv[2]), dataset->size()) : dataset->size();
    ekfslam::SlamConfig config;  // ekf-fr with the defaults
    if (argc > 3) {
      config.config = ekfslam::config::load_config(argv[3]);
    }
    const ekfslam::Camera camera{dataset->camera().intrinsics(), dataset->range_type()};
    ekfslam::Slam slam(config, camera);

    std::printf("# ekfslam %s, %s: timestamp x y z [m] map_size pass_ratio status\n",
                ekfslam::kVersion, ekfslam::to_string(config.method));
    std::size_t failures = 0;
    for (std::size_t i = 0; i < frames; ++i) {
      const ekfslam::io::Frame frame = dataset->frame(i);
      const ekfslam::Result r = slam.process(frame.timestamp, view_of(frame.intensity),
                                             view_of(frame.range), view_of(frame.confidence));
      const Eigen::Vector3d p = r.T_world_cam.translation();
      std::printf("%.6f %.4f %.4f %.4f %zu %.2f %s%s\n", r.timestamp, p.x(), p.y(), p.z(),
                  r.map_size, r.consistency.pass_ratio, r.odometry_status.c_str(),
                  r.consistency.reset ? " reset" : "");
      failures += r.odometry_failed ? 1 : 0;
    }
    std::printf("# %zu frames, %zu odometry failures, %zu map features\n", frames, failures,
                slam.map().size());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "run_dataset: error: %s\n", e.what());
    return 1;
  }
  return EXIT_SUCCESS;
}
