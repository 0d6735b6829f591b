#include "ekfslam/report/svg_plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <tuple>

#include "ekfslam/report/markup.hpp"

namespace ekfslam::report {
namespace {

constexpr double kMarginLeft = 64.0;
constexpr double kMarginRight = 16.0;
constexpr double kMarginBottom = 46.0;
constexpr double kTitleHeight = 26.0;
constexpr double kLegendRowHeight = 18.0;
constexpr double kCharWidth = 6.6;  // average width of a 12 px sans-serif character
constexpr double kLegendSample = 18.0;
constexpr int kTargetTicks = 6;

std::string px(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.1f", value);
  return text;
}

double text_width(const std::string& text) {
  return kCharWidth * static_cast<double>(text.size());
}

// The finite extent of some values (lo > hi while empty).
struct Extent {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  void add(double v) {
    if (std::isfinite(v)) {
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
  }
};

AxisScale axis_for(const Extent& extent, const std::optional<double>& fixed_lo,
                   const std::optional<double>& fixed_hi) {
  const bool empty = extent.lo > extent.hi;
  AxisScale axis = nice_axis(empty ? fixed_lo.value_or(0.0) : extent.lo,
                             empty ? fixed_hi.value_or(1.0) : extent.hi, kTargetTicks);
  if (fixed_lo || fixed_hi) {
    axis = fixed_axis(fixed_lo.value_or(axis.lo), fixed_hi.value_or(axis.hi), kTargetTicks);
  }
  return axis;
}

// Widens `axis` about its centre to `span`, with ticks over the new range.
AxisScale widen(const AxisScale& axis, double span) {
  const double centre = 0.5 * (axis.lo + axis.hi);
  return fixed_axis(centre - 0.5 * span, centre + 0.5 * span, kTargetTicks);
}

}  // namespace

struct SvgPlot::Layout {
  double width = 0.0;
  double height = 0.0;
  double left = 0.0;  // the plot area
  double top = 0.0;
  double area_width = 0.0;
  double area_height = 0.0;
  AxisScale x;
  AxisScale y;
  // Legend entries: index into series_ and position of the entry's sample.
  std::vector<std::pair<std::size_t, PlotPoint>> legend;

  double map_x(double v) const { return (v - x.lo) / (x.hi - x.lo) * area_width; }
  double map_y(double v) const { return area_height - (v - y.lo) / (y.hi - y.lo) * area_height; }
};

SvgPlot::SvgPlot(PlotOptions options) : options_(std::move(options)) {}

SvgPlot& SvgPlot::add_line(std::string label, std::vector<PlotPoint> points, std::string colour,
                           LineStyle style) {
  series_.push_back(
      {Kind::line, std::move(label), std::move(colour), style, std::move(points), {}});
  return *this;
}

SvgPlot& SvgPlot::add_scatter(std::string label, std::vector<PlotPoint> points,
                              std::string colour) {
  series_.push_back({Kind::scatter,
                     std::move(label),
                     std::move(colour),
                     LineStyle::solid,
                     std::move(points),
                     {}});
  return *this;
}

SvgPlot& SvgPlot::add_bars(std::string label, std::vector<PlotRect> bars, std::string colour) {
  series_.push_back(
      {Kind::bars, std::move(label), std::move(colour), LineStyle::solid, {}, std::move(bars)});
  return *this;
}

SvgPlot& SvgPlot::add_vertical_lines(std::string label, std::vector<double> xs,
                                     std::string colour) {
  std::vector<PlotPoint> points;
  points.reserve(xs.size());
  for (const double x : xs) {
    points.push_back({x, 0.0});
  }
  series_.push_back({Kind::vertical_lines,
                     std::move(label),
                     std::move(colour),
                     LineStyle::dashed,
                     std::move(points),
                     {}});
  return *this;
}

SvgPlot& SvgPlot::set_x_categories(std::vector<std::pair<double, std::string>> categories) {
  x_categories_ = std::move(categories);
  return *this;
}

bool SvgPlot::has_data() const {
  return std::any_of(series_.begin(), series_.end(), [](const Series& s) {
    return std::any_of(s.points.begin(), s.points.end(),
                       [](const PlotPoint& p) { return std::isfinite(p.x); }) ||
           !s.rects.empty();
  });
}

std::pair<AxisScale, AxisScale> SvgPlot::axes() const {
  Extent x;
  Extent y;
  for (const Series& s : series_) {
    for (const PlotPoint& p : s.points) {
      if (s.kind == Kind::vertical_lines) {
        x.add(p.x);
      } else if (std::isfinite(p.x) && std::isfinite(p.y)) {
        x.add(p.x);
        y.add(p.y);
      }
    }
    for (const PlotRect& r : s.rects) {
      x.add(r.x0);
      x.add(r.x1);
      y.add(r.y0);
      y.add(r.y1);
    }
  }
  for (const auto& category : x_categories_) {
    x.add(category.first);
  }
  AxisScale x_axis = axis_for(x, options_.x_min, options_.x_max);
  AxisScale y_axis = axis_for(y, options_.y_min, options_.y_max);
  if (options_.equal_aspect) {
    // The plot area's size does not depend on the axes (see render()).
    const double area_w = options_.width - kMarginLeft - kMarginRight;
    const double area_h = options_.height - kMarginBottom - kTitleHeight - kLegendRowHeight;
    const double units_per_px =
        std::max((x_axis.hi - x_axis.lo) / area_w, (y_axis.hi - y_axis.lo) / std::max(area_h, 1.0));
    x_axis = widen(x_axis, units_per_px * area_w);
    y_axis = widen(y_axis, units_per_px * area_h);
  }
  return {x_axis, y_axis};
}

std::string SvgPlot::render() const {
  Layout layout;
  layout.width = options_.width;
  layout.height = options_.height;
  layout.left = kMarginLeft;
  layout.area_width = layout.width - kMarginLeft - kMarginRight;

  // Legend entries flow in rows under the title; one row is always reserved so that the
  // plot area (and so axes()) does not depend on the labels.
  double legend_x = kMarginLeft;
  int legend_rows = 1;
  for (std::size_t i = 0; i < series_.size(); ++i) {
    if (series_[i].label.empty()) {
      continue;
    }
    const double entry = kLegendSample + 6.0 + text_width(series_[i].label) + 16.0;
    if (legend_x + entry > layout.width - kMarginRight && legend_x > kMarginLeft) {
      legend_x = kMarginLeft;
      ++legend_rows;
    }
    const double row_y = kTitleHeight + (legend_rows - 0.5) * kLegendRowHeight;
    layout.legend.push_back({i, {legend_x, row_y}});
    legend_x += entry;
  }
  layout.top = kTitleHeight + kLegendRowHeight;
  // Extra legend rows make the figure taller instead of the plot area smaller.
  layout.height += (legend_rows - 1) * kLegendRowHeight;
  layout.top += (legend_rows - 1) * kLegendRowHeight;
  layout.area_height = options_.height - kMarginBottom - kTitleHeight - kLegendRowHeight;
  std::tie(layout.x, layout.y) = axes();

  std::string svg = "<svg xmlns=\"http://www.w3.org/2000/svg\" class=\"plot\" width=\"" +
                    px(layout.width) + "\" height=\"" + px(layout.height) + "\" viewBox=\"0 0 " +
                    px(layout.width) + " " + px(layout.height) +
                    "\" font-family=\"sans-serif\" font-size=\"12\" role=\"img\">\n";
  svg += "<title>" + escape_xml(options_.title) + "</title>\n";
  svg += "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  svg += "<text x=\"" + px(layout.width / 2) +
         "\" y=\"18\" text-anchor=\"middle\" font-size=\"14\" font-weight=\"bold\">" +
         escape_xml(options_.title) + "</text>\n";
  svg += render_legend(layout);
  svg += render_axes(layout);
  svg += "<svg class=\"plot-area\" x=\"" + px(layout.left) + "\" y=\"" + px(layout.top) +
         "\" width=\"" + px(layout.area_width) + "\" height=\"" + px(layout.area_height) +
         "\" overflow=\"hidden\">\n";
  for (const Series& series : series_) {
    svg += render_series(series, layout);
  }
  if (!has_data()) {
    svg += "<text x=\"" + px(layout.area_width / 2) + "\" y=\"" + px(layout.area_height / 2) +
           "\" text-anchor=\"middle\" fill=\"#888\">no data</text>\n";
  }
  svg += "</svg>\n";
  svg += "<rect x=\"" + px(layout.left) + "\" y=\"" + px(layout.top) + "\" width=\"" +
         px(layout.area_width) + "\" height=\"" + px(layout.area_height) +
         "\" fill=\"none\" stroke=\"#444\"/>\n";
  svg += "</svg>\n";
  return svg;
}

std::string SvgPlot::render_legend(const Layout& layout) const {
  std::string svg;
  for (const auto& [index, at] : layout.legend) {
    const Series& s = series_[index];
    const std::string colour = escape_xml(s.colour);
    const double x0 = at.x;
    const double x1 = at.x + kLegendSample;
    switch (s.kind) {
      case Kind::line:
        svg += "<line x1=\"" + px(x0) + "\" y1=\"" + px(at.y) + "\" x2=\"" + px(x1) + "\" y2=\"" +
               px(at.y) + "\" stroke=\"" + colour + "\" stroke-width=\"2\"" +
               (s.style == LineStyle::dashed ? " stroke-dasharray=\"5,3\"" : "") + "/>\n";
        break;
      case Kind::scatter:
        svg += "<circle cx=\"" + px(0.5 * (x0 + x1)) + "\" cy=\"" + px(at.y) +
               "\" r=\"3\" fill=\"" + colour + "\"/>\n";
        break;
      case Kind::bars:
        svg += "<rect x=\"" + px(x0 + 3) + "\" y=\"" + px(at.y - 6) +
               "\" width=\"12\" height=\"12\" fill=\"" + colour + "\"/>\n";
        break;
      case Kind::vertical_lines:
        svg += "<line x1=\"" + px(0.5 * (x0 + x1)) + "\" y1=\"" + px(at.y - 7) + "\" x2=\"" +
               px(0.5 * (x0 + x1)) + "\" y2=\"" + px(at.y + 7) + "\" stroke=\"" + colour +
               "\" stroke-width=\"1.5\" stroke-dasharray=\"4,3\"/>\n";
        break;
    }
    svg += "<text x=\"" + px(x1 + 6) + "\" y=\"" + px(at.y + 4) + "\">" + escape_xml(s.label) +
           "</text>\n";
  }
  return svg;
}

std::string SvgPlot::render_axes(const Layout& layout) const {
  std::string svg = "<g class=\"axes\" stroke=\"#e4e4e4\">\n";
  const double bottom = layout.top + layout.area_height;
  const double right = layout.left + layout.area_width;
  std::string labels;
  if (x_categories_.empty()) {
    for (const double tick : layout.x.ticks) {
      const double x = layout.left + layout.map_x(tick);
      svg += "<line x1=\"" + px(x) + "\" y1=\"" + px(layout.top) + "\" x2=\"" + px(x) + "\" y2=\"" +
             px(bottom) + "\"/>\n";
      labels += "<text x=\"" + px(x) + "\" y=\"" + px(bottom + 16) + "\" text-anchor=\"middle\">" +
                format_tick(tick, layout.x.step) + "</text>\n";
    }
  } else {
    for (const auto& [position, name] : x_categories_) {
      labels += "<text x=\"" + px(layout.left + layout.map_x(position)) + "\" y=\"" +
                px(bottom + 16) + "\" text-anchor=\"middle\">" + escape_xml(name) + "</text>\n";
    }
  }
  for (const double tick : layout.y.ticks) {
    const double y = layout.top + layout.map_y(tick);
    svg += "<line x1=\"" + px(layout.left) + "\" y1=\"" + px(y) + "\" x2=\"" + px(right) +
           "\" y2=\"" + px(y) + "\"/>\n";
    labels += "<text x=\"" + px(layout.left - 6) + "\" y=\"" + px(y + 4) +
              "\" text-anchor=\"end\">" + format_tick(tick, layout.y.step) + "</text>\n";
  }
  svg += "</g>\n<g class=\"tick-labels\" fill=\"#222\">\n" + labels + "</g>\n";
  svg += "<text x=\"" + px(layout.left + layout.area_width / 2) + "\" y=\"" + px(bottom + 36) +
         "\" text-anchor=\"middle\" font-size=\"13\">" + escape_xml(options_.x_label) + "</text>\n";
  const double y_mid = layout.top + layout.area_height / 2;
  svg += "<text x=\"16\" y=\"" + px(y_mid) + "\" transform=\"rotate(-90 16 " + px(y_mid) +
         ")\" text-anchor=\"middle\" font-size=\"13\">" + escape_xml(options_.y_label) +
         "</text>\n";
  return svg;
}

std::string SvgPlot::render_series(const Series& s, const Layout& layout) const {
  const std::string colour = escape_xml(s.colour);
  std::string svg;
  switch (s.kind) {
    case Kind::line: {
      const std::string open = "<polyline fill=\"none\" stroke=\"" + colour +
                               "\" stroke-width=\"1.6\" stroke-linejoin=\"round\"" +
                               (s.style == LineStyle::dashed ? " stroke-dasharray=\"5,3\"" : "") +
                               " points=\"";
      std::string points;
      const auto flush = [&] {
        if (!points.empty()) {
          svg += open + points + "\"/>\n";
          points.clear();
        }
      };
      for (const PlotPoint& p : s.points) {
        if (!std::isfinite(p.x) || !std::isfinite(p.y)) {
          flush();
          continue;
        }
        points += (points.empty() ? "" : " ") + px(layout.map_x(p.x)) + "," + px(layout.map_y(p.y));
      }
      flush();
      break;
    }
    case Kind::scatter:
      for (const PlotPoint& p : s.points) {
        if (std::isfinite(p.x) && std::isfinite(p.y)) {
          svg += "<circle cx=\"" + px(layout.map_x(p.x)) + "\" cy=\"" + px(layout.map_y(p.y)) +
                 "\" r=\"2\" fill=\"" + colour + "\"/>\n";
        }
      }
      break;
    case Kind::bars:
      for (const PlotRect& r : s.rects) {
        const double x0 = layout.map_x(std::min(r.x0, r.x1));
        const double x1 = layout.map_x(std::max(r.x0, r.x1));
        const double y_top = layout.map_y(std::max(r.y0, r.y1));
        const double y_bottom = layout.map_y(std::min(r.y0, r.y1));
        svg += "<rect x=\"" + px(x0) + "\" y=\"" + px(y_top) + "\" width=\"" + px(x1 - x0) +
               "\" height=\"" + px(y_bottom - y_top) + "\" fill=\"" + colour +
               "\" stroke=\"white\" stroke-width=\"0.5\"/>\n";
      }
      break;
    case Kind::vertical_lines:
      for (const PlotPoint& p : s.points) {
        if (std::isfinite(p.x)) {
          const double x = layout.map_x(p.x);
          svg += "<line x1=\"" + px(x) + "\" y1=\"0\" x2=\"" + px(x) + "\" y2=\"" +
                 px(layout.area_height) + "\" stroke=\"" + colour +
                 "\" stroke-width=\"1\" stroke-dasharray=\"4,3\"/>\n";
        }
      }
      break;
  }
  return svg;
}

}  // namespace ekfslam::report
