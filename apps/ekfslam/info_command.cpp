// `ekfslam info DATASET`: what a dataset is, as the readers see it.

#include <cstdio>
#include <iostream>
#include <optional>
#include <string>

#include "commands.hpp"
#include "ekfslam/config/config.hpp"
#include "ekfslam/io/dataset.hpp"

namespace ekfslam::app {
namespace {

struct InfoOptions {
  std::string dataset;
  std::string config_file;
  std::string format;
  double depth_scale = 0.0;
};

const char* range_type_name(camera::RangeType t) {
  return t == camera::RangeType::radial ? "radial distance" : "z depth";
}

int run_info(const InfoOptions& opt) {
  config::Config cfg;
  if (!opt.config_file.empty()) {
    cfg = config::load_config(opt.config_file);
  }
  if (!opt.format.empty()) {
    cfg.dataset.format = io::parse_dataset_format(opt.format);
  }
  if (opt.depth_scale > 0.0) {
    cfg.dataset.depth_scale = opt.depth_scale;
  }
  const auto dataset = io::open_dataset(opt.dataset, cfg.dataset);
  const auto& K = dataset->camera().intrinsics();
  const std::size_t n = dataset->size();

  std::printf("dataset:      %s\n", dataset->root().string().c_str());
  std::printf("format:       %s\n", io::to_string(dataset->format()).c_str());
  std::printf("frames:       %zu\n", n);
  std::printf("resolution:   %d x %d\n", K.width, K.height);
  std::printf("camera:       fx %.3f  fy %.3f  cx %.3f  cy %.3f\n", K.fx, K.fy, K.cx, K.cy);
  std::printf("distortion:   k1 %.5g  k2 %.5g  p1 %.5g  p2 %.5g  k3 %.5g\n", K.k1, K.k2, K.p1, K.p2,
              K.k3);
  std::printf("camera from:  %s\n", dataset->camera_source().c_str());
  std::printf("range:        %s\n", range_type_name(dataset->range_type()));
  if (n > 0) {
    const double t0 = dataset->timestamp(0);
    const double t1 = dataset->timestamp(n - 1);
    std::printf("time:         %.6f .. %.6f s (duration %.3f s)\n", t0, t1, t1 - t0);
  }
  const auto& gt = dataset->ground_truth();
  if (gt) {
    std::printf("ground truth: yes, %zu poses, path length %.3f m\n", gt->size(),
                io::path_length(*gt));
  } else {
    std::printf("ground truth: no\n");
  }
  return 0;
}

}  // namespace

Subcommand add_info_command(CLI::App& app) {
  auto opt = std::make_shared<InfoOptions>();
  CLI::App* cmd = app.add_subcommand("info",
                                     "Print what a dataset holds: format, frames, camera, "
                                     "duration, ground truth");
  cmd->add_option("dataset", opt->dataset, "Dataset folder (TUM RGB-D, ToF folder or SR4000)")
      ->required();
  cmd->add_option("--config", opt->config_file, "YAML configuration file")
      ->check(CLI::ExistingFile);
  cmd->add_option("--format", opt->format, "Force the dataset format instead of detecting it")
      ->check(CLI::IsMember(io::dataset_format_names()));
  cmd->add_option("--depth-scale", opt->depth_scale,
                  "Raw depth units per metre (overrides camera.yaml and the format default)")
      ->check(CLI::Range(1e-6, 1e9, "POSITIVE"));
  return {cmd, [opt] { return run_info(*opt); }};
}

}  // namespace ekfslam::app
