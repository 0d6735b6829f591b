#include "ekfslam/viz/map_image.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

#include "ekfslam/viz/colors.hpp"

namespace ekfslam::viz {

cv::Mat render_map_top_down(const std::vector<MapPoint>& points, double voxel_size_m,
                            const std::vector<LabelledPath>& paths, int max_size_px) {
  constexpr PlotView kView = PlotView::top_down;
  Bounds2 bounds = bounds_of(paths, kView);
  for (const MapPoint& p : points) {
    bounds.extend(view_coordinates(p.p_world, kView));
  }
  // The canvas takes the map's aspect (within 1:2 and 2:1) at max_size_px on its long side.
  const Vec2 span = bounds.empty() ? Vec2(1.0, 1.0) : Vec2((bounds.max - bounds.min).cwiseMax(0.5));
  const double aspect = std::clamp(span.y() / span.x(), 0.5, 2.0);
  const int size = std::max(max_size_px, 300);
  const cv::Size canvas_size = aspect <= 1.0
                                   ? cv::Size(size, static_cast<int>(std::lround(size * aspect)))
                                   : cv::Size(static_cast<int>(std::lround(size / aspect)), size);
  cv::Mat canvas(canvas_size, CV_8UC3, kBackgroundColor);
  const PlotArea plot(cv::Rect(0, 0, canvas.cols, canvas.rows), bounds, true);
  plot.draw_axes(canvas, x_axis_label(kView), y_axis_label(kView));

  // Each point a square of its voxel's size; the topmost (smallest Y) wins a pixel.
  const cv::Rect inner = plot.inner();
  const int half =
      std::max(0, static_cast<int>(std::ceil(voxel_size_m * plot.pixels_per_metre_x() / 2.0)) - 1);
  cv::Mat top_y(inner.size(), CV_64FC1, cv::Scalar(std::numeric_limits<double>::infinity()));
  cv::Mat inside = canvas(inner);
  for (const MapPoint& p : points) {
    const cv::Point2d c = plot.to_canvas(view_coordinates(p.p_world, kView));
    const int cu = static_cast<int>(std::lround(c.x)) - inner.x;
    const int cv_row = static_cast<int>(std::lround(c.y)) - inner.y;
    for (int v = std::max(0, cv_row - half); v <= std::min(inner.height - 1, cv_row + half); ++v) {
      auto* top = top_y.ptr<double>(v);
      auto* pixel = inside.ptr<cv::Vec3b>(v);
      for (int u = std::max(0, cu - half); u <= std::min(inner.width - 1, cu + half); ++u) {
        if (p.p_world.y() < top[u]) {
          top[u] = p.p_world.y();
          pixel[u] = cv::Vec3b(p.intensity, p.intensity, p.intensity);
        }
      }
    }
  }
  draw_paths(canvas, plot, paths, kView);
  draw_path_legend(canvas, plot, paths, kView);
  return canvas;
}

}  // namespace ekfslam::viz
