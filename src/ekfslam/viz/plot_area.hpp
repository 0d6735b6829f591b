#pragma once
// A rectangle of a canvas that shows a window of the world in metres, with a grid, ticks and
// axis labels; the drawing helpers that the overlay's trajectory panel, the trajectory plots
// and the map image share.

#include <opencv2/core/mat.hpp>

#include <cstddef>
#include <limits>
#include <string>
#include <vector>

#include "ekfslam/core/types.hpp"

namespace ekfslam::viz {

/// Which world plane a plot shows (world frame of SPEC §1: X right, Y down, Z forward).
enum class PlotView {
  top_down,  ///< X to the right, Z up the screen (seen from above)
  side,      ///< Z to the right, height −Y up the screen
};

/// The plot coordinates of a world point in a view.
inline Vec2 view_coordinates(const Vec3& p_world, PlotView view) {
  return view == PlotView::top_down ? Vec2(p_world.x(), p_world.z())
                                    : Vec2(p_world.z(), -p_world.y());
}
/// The axis labels of a view, with units.
inline const char* x_axis_label(PlotView view) {
  return view == PlotView::top_down ? "X [m]" : "Z [m]";
}
inline const char* y_axis_label(PlotView view) {
  return view == PlotView::top_down ? "Z [m]" : "height -Y [m]";
}

/// An axis-aligned box in plot coordinates (metres); empty until extended.
struct Bounds2 {
  Vec2 min = Vec2::Constant(std::numeric_limits<double>::infinity());
  Vec2 max = Vec2::Constant(-std::numeric_limits<double>::infinity());

  bool empty() const { return !(min.x() <= max.x() && min.y() <= max.y()); }
  /// Grows the box to hold p (non-finite points are ignored).
  void extend(const Vec2& p);
};

/// The step of "nice" tick values (1, 2 or 5 times a power of ten) that puts about
/// `target_ticks` ticks on `span`; 1 for a span that is not positive and finite.
double nice_tick_step(double span, int target_ticks);

class PlotArea {
 public:
  /// Shows `world` (grown by 5 % and to at least `min_span_m` on each axis) in `area` of a
  /// canvas, leaving room on the left and at the bottom for the tick labels. The plot's y
  /// axis points up on the screen. With `equal_scale`, one metre is as long on both axes
  /// (the window grows along one of them to fill the area).
  PlotArea(const cv::Rect& area, Bounds2 world, bool equal_scale, double min_span_m = 0.5);

  /// Sub-pixel canvas position of a plot point.
  cv::Point2d to_canvas(const Vec2& p) const;
  /// The rectangle inside the axes.
  const cv::Rect& inner() const { return inner_; }
  /// The plot window actually shown.
  const Bounds2& window() const { return window_; }
  /// Pixels per metre along x (and along y with equal_scale).
  double pixels_per_metre_x() const { return scale_x_; }

  /// Grid lines and tick labels at nice steps, the frame, and the axis labels.
  void draw_axes(cv::Mat& canvas, const std::string& x_label, const std::string& y_label) const;
  /// An anti-aliased polyline through the points, clipped to the inner rectangle.
  void draw_path(cv::Mat& canvas, const std::vector<Vec2>& points, const cv::Scalar& color,
                 int thickness) const;

 private:
  cv::Rect inner_;
  Bounds2 window_;
  double scale_x_ = 1.0;
  double scale_y_ = 1.0;
};

/// A '+' of arms `half_size` pixels centred on the pixel nearest `centre` (crisp: no
/// anti-aliasing, so its pixels have exactly `color`).
void draw_plus(cv::Mat& canvas, const cv::Point2d& centre, int half_size, const cv::Scalar& color,
               int thickness = 1);

/// How an entry of a legend is drawn: a line, a '+', or a circle.
enum class LegendMark { line, plus, circle };

struct LegendEntry {
  std::string label;
  cv::Scalar color;
  LegendMark mark = LegendMark::line;
};

/// The size of the box draw_legend() draws for these entries.
cv::Size legend_size(const std::vector<LegendEntry>& entries);

/// A boxed legend, one entry per row, its top-left corner at `top_left`.
void draw_legend(cv::Mat& canvas, const cv::Point& top_left,
                 const std::vector<LegendEntry>& entries);

/// Text with its baseline at `origin` (Hershey simplex at `scale`, anti-aliased).
void draw_text(cv::Mat& canvas, const std::string& text, const cv::Point& origin,
               const cv::Scalar& color, double scale = 0.45, int thickness = 1);

}  // namespace ekfslam::viz
