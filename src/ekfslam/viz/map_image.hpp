#pragma once
// The terrain map seen from above (the paper's Fig. 4–5 as an image): every map point drawn
// at its X–Z position in its intensity, the topmost point (smallest Y, world Y points down)
// winning where several fall on one pixel, with trajectories drawn over it, axes in metres
// and a legend.

#include <opencv2/core/mat.hpp>

#include <vector>

#include "ekfslam/viz/trajectory_plot.hpp"
#include "ekfslam/viz/voxel_map.hpp"

namespace ekfslam::viz {

/// `voxel_size_m` sets the size of a point's square (at least one pixel); the image's
/// longer side is about `max_size_px` pixels.
cv::Mat render_map_top_down(const std::vector<MapPoint>& points, double voxel_size_m,
                            const std::vector<LabelledPath>& paths, int max_size_px = 1000);

}  // namespace ekfslam::viz
