#include "ekfslam/viz/plot_area.hpp"

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>

#include "ekfslam/viz/colors.hpp"

namespace ekfslam::viz {
namespace {

constexpr int kLeftMargin = 62;
constexpr int kBottomMargin = 40;
constexpr int kTopMargin = 8;
constexpr int kRightMargin = 14;
constexpr int kSubPixelBits = 3;  // cv drawing with 1/8-pixel coordinates
constexpr double kSubPixel = 1 << kSubPixelBits;
constexpr double kLabelScale = 0.42;

cv::Point sub_pixel(const cv::Point2d& p) {
  return {static_cast<int>(std::lround(p.x * kSubPixel)),
          static_cast<int>(std::lround(p.y * kSubPixel))};
}

std::string tick_label(double value, double step) {
  std::array<char, 32> text{};
  const int decimals = step >= 1.0 ? 0 : step >= 0.1 ? 1 : step >= 0.01 ? 2 : 3;
  std::snprintf(text.data(), text.size(), "%.*f", decimals,
                std::abs(value) < step * 1e-6 ? 0.0 : value);
  return text.data();
}

cv::Size text_size(const std::string& text, double scale, int thickness = 1) {
  int baseline = 0;
  return cv::getTextSize(text, cv::FONT_HERSHEY_SIMPLEX, scale, thickness, &baseline);
}

/// Text turned a quarter left (reading upwards), centred on `centre`.
void draw_vertical_text(cv::Mat& canvas, const std::string& text, const cv::Point& centre) {
  const cv::Size size = text_size(text, kLabelScale);
  cv::Mat strip(size.height + 8, size.width + 4, canvas.type(), kBackgroundColor);
  draw_text(strip, text, {2, size.height + 3}, kTextColor, kLabelScale);
  cv::Mat turned;
  cv::rotate(strip, turned, cv::ROTATE_90_COUNTERCLOCKWISE);
  const cv::Rect target(centre.x - turned.cols / 2, centre.y - turned.rows / 2, turned.cols,
                        turned.rows);
  const cv::Rect clipped = target & cv::Rect(0, 0, canvas.cols, canvas.rows);
  if (clipped.area() > 0) {
    turned(cv::Rect(clipped.x - target.x, clipped.y - target.y, clipped.width, clipped.height))
        .copyTo(canvas(clipped));
  }
}

}  // namespace

void Bounds2::extend(const Vec2& p) {
  if (!p.allFinite()) {
    return;
  }
  min = min.cwiseMin(p);
  max = max.cwiseMax(p);
}

double nice_tick_step(double span, int target_ticks) {
  if (!(span > 0.0) || !std::isfinite(span) || target_ticks < 1) {
    return 1.0;
  }
  const double raw = span / target_ticks;
  const double power = std::pow(10.0, std::floor(std::log10(raw)));
  for (const double factor : {1.0, 2.0, 5.0}) {
    if (raw <= factor * power) {
      return factor * power;
    }
  }
  return 10.0 * power;
}

PlotArea::PlotArea(const cv::Rect& area, Bounds2 world, bool equal_scale, double min_span_m)
    : inner_(area.x + kLeftMargin, area.y + kTopMargin,
             std::max(1, area.width - kLeftMargin - kRightMargin),
             std::max(1, area.height - kTopMargin - kBottomMargin)) {
  if (world.empty()) {
    world.extend(Vec2::Zero());
  }
  const Vec2 centre = 0.5 * (world.min + world.max);
  Vec2 span = (world.max - world.min).cwiseMax(min_span_m) * 1.05;
  scale_x_ = inner_.width / span.x();
  scale_y_ = inner_.height / span.y();
  if (equal_scale) {
    scale_x_ = scale_y_ = std::min(scale_x_, scale_y_);
    span = Vec2(inner_.width / scale_x_, inner_.height / scale_y_);
  }
  window_.min = centre - 0.5 * span;
  window_.max = centre + 0.5 * span;
}

cv::Point2d PlotArea::to_canvas(const Vec2& p) const {
  return {inner_.x + (p.x() - window_.min.x()) * scale_x_,
          inner_.y + inner_.height - (p.y() - window_.min.y()) * scale_y_};
}

void PlotArea::draw_axes(cv::Mat& canvas, const std::string& x_label,
                         const std::string& y_label) const {
  const int right = inner_.x + inner_.width;
  const int bottom = inner_.y + inner_.height;
  const double step_x = nice_tick_step(window_.max.x() - window_.min.x(), 6);
  for (double t = std::ceil(window_.min.x() / step_x) * step_x; t <= window_.max.x(); t += step_x) {
    const int x = static_cast<int>(std::lround(to_canvas(Vec2(t, 0.0)).x));
    cv::line(canvas, {x, inner_.y}, {x, bottom}, kGridColor, 1);
    const std::string label = tick_label(t, step_x);
    draw_text(canvas, label, {x - text_size(label, kLabelScale).width / 2, bottom + 16}, kTextColor,
              kLabelScale);
  }
  const double step_y = nice_tick_step(window_.max.y() - window_.min.y(), 6);
  for (double t = std::ceil(window_.min.y() / step_y) * step_y; t <= window_.max.y(); t += step_y) {
    const int y = static_cast<int>(std::lround(to_canvas(Vec2(0.0, t)).y));
    cv::line(canvas, {inner_.x, y}, {right, y}, kGridColor, 1);
    const std::string label = tick_label(t, step_y);
    draw_text(canvas, label, {inner_.x - 6 - text_size(label, kLabelScale).width, y + 5},
              kTextColor, kLabelScale);
  }
  cv::rectangle(canvas, inner_, kAxisColor, 1);
  draw_text(canvas, x_label,
            {inner_.x + inner_.width / 2 - text_size(x_label, kLabelScale).width / 2, bottom + 34},
            kTextColor, kLabelScale);
  draw_vertical_text(canvas, y_label, {inner_.x - 50, inner_.y + inner_.height / 2});
}

void PlotArea::draw_path(cv::Mat& canvas, const std::vector<Vec2>& points, const cv::Scalar& color,
                         int thickness) const {
  if (points.empty()) {
    return;
  }
  cv::Mat inside = canvas(inner_);  // drawing in this view clips to the axes
  std::vector<cv::Point> polyline;
  polyline.reserve(points.size());
  for (const Vec2& p : points) {
    const cv::Point2d c = to_canvas(p);
    polyline.push_back(sub_pixel({c.x - inner_.x, c.y - inner_.y}));
  }
  cv::polylines(inside, polyline, false, color, thickness, cv::LINE_AA, kSubPixelBits);
}

void draw_plus(cv::Mat& canvas, const cv::Point2d& centre, int half_size, const cv::Scalar& color,
               int thickness) {
  const cv::Point c(static_cast<int>(std::lround(centre.x)),
                    static_cast<int>(std::lround(centre.y)));
  cv::line(canvas, {c.x - half_size, c.y}, {c.x + half_size, c.y}, color, thickness, cv::LINE_8);
  cv::line(canvas, {c.x, c.y - half_size}, {c.x, c.y + half_size}, color, thickness, cv::LINE_8);
}

constexpr int kLegendRow = 18, kLegendMark = 26, kLegendPad = 6;

cv::Size legend_size(const std::vector<LegendEntry>& entries) {
  int width = 0;
  for (const LegendEntry& e : entries) {
    width = std::max(width, text_size(e.label, kLabelScale).width);
  }
  return {width + kLegendMark + 3 * kLegendPad,
          static_cast<int>(entries.size()) * kLegendRow + kLegendPad};
}

void draw_legend(cv::Mat& canvas, const cv::Point& top_left,
                 const std::vector<LegendEntry>& entries) {
  if (entries.empty()) {
    return;
  }
  constexpr int kRow = kLegendRow, kMark = kLegendMark, kPad = kLegendPad;
  const cv::Rect box(top_left, legend_size(entries));
  cv::rectangle(canvas, box, kBackgroundColor, cv::FILLED);
  cv::rectangle(canvas, box, kAxisColor, 1);
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const int y = top_left.y + kPad + static_cast<int>(i) * kRow + kRow / 2 - 2;
    const int x = top_left.x + kPad;
    const LegendEntry& e = entries[i];
    switch (e.mark) {
      case LegendMark::line:
        cv::line(canvas, {x, y}, {x + kMark, y}, e.color, 2, cv::LINE_AA);
        break;
      case LegendMark::plus:
        draw_plus(canvas, {x + kMark / 2.0, static_cast<double>(y)}, 4, e.color);
        break;
      case LegendMark::circle:
        cv::circle(canvas, {x + kMark / 2, y}, 5, e.color, 2, cv::LINE_AA);
        break;
    }
    draw_text(canvas, e.label, {x + kMark + kPad, y + 5}, kTextColor, kLabelScale);
  }
}

void draw_text(cv::Mat& canvas, const std::string& text, const cv::Point& origin,
               const cv::Scalar& color, double scale, int thickness) {
  cv::putText(canvas, text, origin, cv::FONT_HERSHEY_SIMPLEX, scale, color, thickness, cv::LINE_AA);
}

}  // namespace ekfslam::viz
