#pragma once
// A small builder of SVG plots: lines, scatter points, bars (histograms, stacked bars) and
// vertical marker lines on linear axes with ticks, grid, axis labels, a title and a legend.
// The output is a self-contained <svg> element (no scripts, no ids), ready to inline in HTML.
//
//   SvgPlot plot({.title = "Position error", .x_label = "time [s]", .y_label = "error [m]"});
//   plot.add_line("ekf", points, "#d62728");
//   html += plot.render();

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "ekfslam/report/axis_scale.hpp"

namespace ekfslam::report {

struct PlotPoint {
  double x = 0.0;
  double y = 0.0;
};

/// An axis-aligned box in data coordinates: a bar from y0 to y1 over [x0, x1].
struct PlotRect {
  double x0 = 0.0;
  double x1 = 0.0;
  double y0 = 0.0;
  double y1 = 0.0;
};

enum class LineStyle { solid, dashed };

struct PlotOptions {
  std::string title{};
  std::string x_label{};
  std::string y_label{};
  int width = 640;   ///< [px], the whole figure
  int height = 360;  ///< [px]
  /// One data unit is as long on both axes (maps, trajectories): the shorter range grows.
  bool equal_aspect = false;
  /// Fixed axis ends; the free ends follow the data.
  std::optional<double> x_min{};
  std::optional<double> x_max{};
  std::optional<double> y_min{};
  std::optional<double> y_max{};
};

class SvgPlot {
 public:
  explicit SvgPlot(PlotOptions options);

  /// A line through `points` in order; a non-finite point breaks it. An empty label keeps
  /// the series out of the legend (as for every add_*).
  SvgPlot& add_line(std::string label, std::vector<PlotPoint> points, std::string colour,
                    LineStyle style = LineStyle::solid);
  /// A dot at every finite point.
  SvgPlot& add_scatter(std::string label, std::vector<PlotPoint> points, std::string colour);
  /// Filled boxes (histogram bins, stacked bar segments).
  SvgPlot& add_bars(std::string label, std::vector<PlotRect> bars, std::string colour);
  /// Dashed vertical lines across the whole plot at each x (events such as resets).
  SvgPlot& add_vertical_lines(std::string label, std::vector<double> xs, std::string colour);
  /// Labels at given x positions instead of numeric x ticks (bar charts of categories).
  SvgPlot& set_x_categories(std::vector<std::pair<double, std::string>> categories);

  /// The axes render() draws: the data ranges (and fixed ends), widened to nice ticks,
  /// then, with equal_aspect, the shorter one widened about its centre.
  std::pair<AxisScale, AxisScale> axes() const;

  /// The <svg> element; a plot without data shows its frame and "no data".
  std::string render() const;

 private:
  enum class Kind { line, scatter, bars, vertical_lines };
  struct Series {
    Kind kind = Kind::line;
    std::string label;
    std::string colour;
    LineStyle style = LineStyle::solid;
    std::vector<PlotPoint> points;  // line, scatter; vertical lines use x only
    std::vector<PlotRect> rects;    // bars
  };
  struct Layout;

  bool has_data() const;
  std::string render_legend(const Layout& layout) const;
  std::string render_axes(const Layout& layout) const;
  std::string render_series(const Series& series, const Layout& layout) const;

  PlotOptions options_;
  std::vector<Series> series_;
  std::vector<std::pair<double, std::string>> x_categories_;
};

}  // namespace ekfslam::report
