#include "ekfslam/viz/trajectory_plot.hpp"

#include <opencv2/imgproc.hpp>

#include <cmath>
#include <limits>

#include "ekfslam/viz/colors.hpp"

namespace ekfslam::viz {
namespace {

cv::Point rounded(const cv::Point2d& p) {
  return {static_cast<int>(std::lround(p.x)), static_cast<int>(std::lround(p.y))};
}

std::vector<Vec2> projected(const std::vector<Vec3>& positions, PlotView view) {
  std::vector<Vec2> points;
  points.reserve(positions.size());
  for (const Vec3& p : positions) {
    points.push_back(view_coordinates(p, view));
  }
  return points;
}

}  // namespace

std::vector<Vec3> positions_of(const io::Trajectory& trajectory) {
  std::vector<Vec3> positions;
  positions.reserve(trajectory.size());
  for (const io::StampedPose& pose : trajectory) {
    positions.push_back(pose.T_world_cam.t);
  }
  return positions;
}

io::Trajectory poses_between(const io::Trajectory& trajectory, double begin_s, double end_s,
                             double margin_s) {
  io::Trajectory within;
  for (const io::StampedPose& pose : trajectory) {
    if (pose.timestamp >= begin_s - margin_s && pose.timestamp <= end_s + margin_s) {
      within.push_back(pose);
    }
  }
  return within;
}

Bounds2 bounds_of(const std::vector<LabelledPath>& paths, PlotView view) {
  Bounds2 bounds;
  for (const LabelledPath& path : paths) {
    for (const Vec3& p : path.positions) {
      bounds.extend(view_coordinates(p, view));
    }
  }
  return bounds;
}

void draw_paths(cv::Mat& canvas, const PlotArea& plot, const std::vector<LabelledPath>& paths,
                PlotView view) {
  cv::Mat inside = canvas(plot.inner());  // marks clip to the axes
  const cv::Point2d origin(plot.inner().x, plot.inner().y);
  for (const LabelledPath& path : paths) {
    if (path.positions.empty()) {
      continue;
    }
    const std::vector<Vec2> points = projected(path.positions, view);
    plot.draw_path(canvas, points, path.color, 2);
    const cv::Point start = rounded(plot.to_canvas(points.front()) - origin);
    const cv::Point end = rounded(plot.to_canvas(points.back()) - origin);
    cv::circle(inside, start, 6, path.color, 2, cv::LINE_AA);
    cv::rectangle(inside, cv::Rect(end.x - 5, end.y - 5, 11, 11), path.color, 2, cv::LINE_AA);
  }
}

void draw_path_legend(cv::Mat& canvas, const PlotArea& plot, const std::vector<LabelledPath>& paths,
                      PlotView view) {
  std::vector<LegendEntry> entries;
  for (const LabelledPath& path : paths) {
    entries.push_back({path.label, path.color, LegendMark::line});
  }
  const cv::Size size = legend_size(entries);
  const cv::Rect& r = plot.inner();
  constexpr int kInset = 8;
  const int left = r.x + kInset, right = r.x + r.width - kInset - size.width;
  const int top = r.y + kInset, bottom = r.y + r.height - kInset - size.height;
  cv::Point best(left, top);
  std::size_t fewest = std::numeric_limits<std::size_t>::max();
  for (const cv::Point& corner : {cv::Point(left, top), cv::Point(right, top),
                                  cv::Point(left, bottom), cv::Point(right, bottom)}) {
    const cv::Rect box(corner, size);
    std::size_t covered = 0;
    for (const LabelledPath& path : paths) {
      for (const Vec3& p : path.positions) {
        const cv::Point2d c = plot.to_canvas(view_coordinates(p, view));
        covered += box.contains(cv::Point(static_cast<int>(c.x), static_cast<int>(c.y))) ? 1 : 0;
      }
    }
    if (covered < fewest) {
      fewest = covered;
      best = corner;
    }
  }
  draw_legend(canvas, best, entries);
}

cv::Mat plot_trajectories(const std::vector<LabelledPath>& paths, PlotView view,
                          const cv::Size& size) {
  cv::Mat canvas(size, CV_8UC3, kBackgroundColor);
  const PlotArea plot(cv::Rect(0, 0, size.width, size.height), bounds_of(paths, view),
                      view == PlotView::top_down);
  plot.draw_axes(canvas, x_axis_label(view), y_axis_label(view));
  draw_paths(canvas, plot, paths, view);
  draw_path_legend(canvas, plot, paths, view);
  return canvas;
}

}  // namespace ekfslam::viz
