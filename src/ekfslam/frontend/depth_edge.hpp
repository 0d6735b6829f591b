#pragma once
// Keypoints on depth discontinuities [extension, not in the paper]. A keypoint takes the
// range of one pixel; where the surface under it breaks (an object's silhouette), that range
// belongs to the foreground or the background by chance, and ToF cameras mix the two (mixed
// pixels), RGB-D cameras misregister depth and colour by a few pixels. Such a 3-D point is
// not where the feature is; the filter, which measures a feature's depth only once, keeps the
// error for the feature's whole life.

#include <opencv2/core/mat.hpp>

namespace ekfslam::frontend {

/// True when a pixel of the (2·radius + 1)² window around (u, v) (clipped to the image) has
/// no valid range (not finite or ≤ 0), or differs from the range at (u, v) by more than
/// `max_step_m`. `range` is CV_32FC1; (u, v) inside it with a valid range; radius ≥ 0.
bool on_depth_edge(const cv::Mat& range, int u, int v, int radius, double max_step_m);

}  // namespace ekfslam::frontend
