// `ekfslam plot [--gt GT.txt] --est A.txt [--est B.txt ...] [--label L ...] --out DIR`:
// the trajectories together as DIR/top_down.png (X–Z, equal scale) and DIR/side.png
// (Z against height), with axes in metres and a legend. The ground truth is drawn over the
// time span of the estimates, or whole with --full-gt. With --map FILE.ply also
// DIR/map_top_down.png: the trajectories over the terrain map (the paper's Fig. 4–5).

#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "commands.hpp"
#include "ekfslam/core/error.hpp"
#include "ekfslam/io/output_folder.hpp"
#include "ekfslam/io/trajectory.hpp"
#include "ekfslam/viz/colors.hpp"
#include "ekfslam/viz/map_image.hpp"
#include "ekfslam/viz/ply_writer.hpp"
#include "ekfslam/viz/trajectory_plot.hpp"

namespace ekfslam::app {
namespace {

struct PlotOptions {
  std::string gt_file;
  std::vector<std::string> est_files;
  std::vector<std::string> labels;
  std::string out;
  bool full_gt = false;
  std::string map;  // a terrain map (ekfslam run --map) to draw them over
  double voxel_size_m = 0.05;
};

// A file's label: its name without extension, or its folder's name for the
// `ekfslam run` output `DIR/trajectory.txt`.
std::string label_from_path(const std::filesystem::path& path) {
  const std::string stem = path.stem().string();
  if (stem == "trajectory" && path.has_parent_path() && !path.parent_path().filename().empty()) {
    return path.parent_path().filename().string();
  }
  return stem;
}

int run_plot(const PlotOptions& opt) {
  if (!opt.labels.empty() && opt.labels.size() != opt.est_files.size()) {
    throw ConfigError("--label given " + std::to_string(opt.labels.size()) + " times for " +
                      std::to_string(opt.est_files.size()) + " --est files (give one per --est)");
  }
  std::vector<viz::LabelledPath> paths;
  double begin_s = INFINITY, end_s = -INFINITY;
  for (std::size_t i = 0; i < opt.est_files.size(); ++i) {
    const io::Trajectory estimate = io::read_tum_trajectory(opt.est_files[i]);
    for (const io::StampedPose& pose : estimate) {
      begin_s = std::min(begin_s, pose.timestamp);
      end_s = std::max(end_s, pose.timestamp);
    }
    const std::string label =
        opt.labels.empty() ? label_from_path(opt.est_files[i]) : opt.labels[i];
    paths.push_back({label, viz::positions_of(estimate), viz::path_color(i)});
  }
  if (!opt.gt_file.empty()) {  // drawn first, under the estimates
    const io::Trajectory truth = io::read_tum_trajectory(opt.gt_file);
    constexpr double kMaxDt = 0.02;  // s, as `ekfslam eval` associates poses
    paths.insert(
        paths.begin(),
        {"ground truth",
         viz::positions_of(opt.full_gt ? truth : viz::poses_between(truth, begin_s, end_s, kMaxDt)),
         viz::kGroundTruthColor});
  }
  const std::filesystem::path out(opt.out);
  io::create_output_folder(out);
  for (const auto& [name, view] : {std::pair{"top_down.png", viz::PlotView::top_down},
                                   std::pair{"side.png", viz::PlotView::side}}) {
    const std::filesystem::path file = out / name;
    if (!cv::imwrite(file.string(), viz::plot_trajectories(paths, view))) {
      throw InputError("cannot write " + file.string());
    }
    std::printf("wrote %s\n", file.c_str());
  }
  if (!opt.map.empty()) {  // the paper's Fig. 4-5: every trajectory over one terrain map
    const std::filesystem::path file = out / "map_top_down.png";
    if (!cv::imwrite(file.string(),
                     viz::render_map_top_down(viz::read_ply(opt.map), opt.voxel_size_m, paths))) {
      throw InputError("cannot write " + file.string());
    }
    std::printf("wrote %s\n", file.c_str());
  }
  return 0;
}

}  // namespace

Subcommand add_plot_command(CLI::App& app) {
  auto opt = std::make_shared<PlotOptions>();
  CLI::App* cmd = app.add_subcommand(
      "plot", "Plot trajectories together: DIR/top_down.png (X-Z) and DIR/side.png (Z-height)");
  cmd->add_option("--gt", opt->gt_file, "Ground-truth TUM trajectory (drawn in black)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--est", opt->est_files, "Estimated TUM trajectory (repeat for several)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--label", opt->labels,
                  "Legend label of each --est, in order (default: the file name, or the "
                  "folder name for DIR/trajectory.txt)");
  cmd->add_option("--out", opt->out, "Output folder (created if missing)")->required();
  cmd->add_option("--map", opt->map,
                  "Terrain map of `ekfslam run --map` (PLY): also DIR/map_top_down.png, the "
                  "trajectories over the map seen from above")
      ->check(CLI::ExistingFile);
  cmd->add_option("--voxel-size", opt->voxel_size_m, "The map's voxel size [m] (its point size)")
      ->check(CLI::Range(0.001, 10.0))
      ->capture_default_str();
  cmd->add_flag("--full-gt", opt->full_gt,
                "Draw all of the ground truth (default: only over the estimates' time span)");
  return {cmd, [opt] { return run_plot(*opt); }};
}

}  // namespace ekfslam::app
