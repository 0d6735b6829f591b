#pragma once
// Trajectory plots as PNG-ready images: several trajectories (methods and ground truth) in
// one view, top-down (X–Z, equal scale) or side (Z against height −Y), with axes in metres,
// a legend, a circle at each start and a square at each end.

#include <opencv2/core/mat.hpp>

#include <string>
#include <vector>

#include "ekfslam/core/types.hpp"
#include "ekfslam/io/trajectory.hpp"
#include "ekfslam/viz/plot_area.hpp"

namespace ekfslam::viz {

struct LabelledPath {
  std::string label;
  std::vector<Vec3> positions;  ///< world frame, metres
  cv::Scalar color;
};

/// The positions of a trajectory, in order.
std::vector<Vec3> positions_of(const io::Trajectory& trajectory);

/// The poses of `trajectory` with begin_s − margin_s ≤ timestamp ≤ end_s + margin_s (e.g. the
/// ground truth over the span of a run that covered only part of a sequence).
io::Trajectory poses_between(const io::Trajectory& trajectory, double begin_s, double end_s,
                             double margin_s);

/// The box that holds every position of the paths in `view`.
Bounds2 bounds_of(const std::vector<LabelledPath>& paths, PlotView view);

/// The paths on an existing plot (its axes drawn by the caller), a circle at each start and
/// a square at each end.
void draw_paths(cv::Mat& canvas, const PlotArea& plot, const std::vector<LabelledPath>& paths,
                PlotView view);

/// The paths' legend (one line per path) in the corner of the plot that covers the fewest
/// of their points.
void draw_path_legend(cv::Mat& canvas, const PlotArea& plot, const std::vector<LabelledPath>& paths,
                      PlotView view);

/// A white canvas of `size` with the paths in `view` and their legend.
cv::Mat plot_trajectories(const std::vector<LabelledPath>& paths, PlotView view,
                          const cv::Size& size = {900, 760});

}  // namespace ekfslam::viz
