#include "ekfslam/viz/overlay.hpp"

#include <Eigen/Eigenvalues>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

#include "ekfslam/core/chi_square.hpp"
#include "ekfslam/core/error.hpp"
#include "ekfslam/core/quaternion.hpp"
#include "ekfslam/viz/colors.hpp"
#include "ekfslam/viz/plot_area.hpp"

namespace ekfslam::viz {
namespace {

using pipeline::FeatureRecord;
using pipeline::FeatureStatus;

constexpr int kEllipseShiftBits = 4;  // ellipses with 1/16-pixel centre and axes
constexpr int kPlusHalfSize = 4;
constexpr int kLineHeight = 20;
constexpr int kTextLines = 6;

int even_up(int n) {
  return n + (n % 2);
}

int image_scale(int image_height, const OverlayConfig& config) {
  if (config.image_scale > 0) {
    return config.image_scale;
  }
  return std::max(1, (config.min_image_height + image_height - 1) / image_height);
}

/// Pixel (u, v) of the image drawn `scale` times larger: pixel centres go to the centres of
/// the scale × scale blocks (as cv::resize maps them).
cv::Point2d scaled(const Vec2& pixel, int scale) {
  return {(pixel.x() + 0.5) * scale - 0.5, (pixel.y() + 0.5) * scale - 0.5};
}

cv::Scalar status_color(FeatureStatus status) {
  switch (status) {
    case FeatureStatus::low_innovation_inlier:
      return kLowInnovationInlierColor;
    case FeatureStatus::high_innovation_inlier:
      return kHighInnovationInlierColor;
    case FeatureStatus::outlier:
      return kOutlierColor;
    default:
      return kUnmatchedColor;
  }
}

/// Drawing order: unmatched at the bottom, inliers on top.
int draw_rank(FeatureStatus status) {
  switch (status) {
    case FeatureStatus::unmatched:
      return 0;
    case FeatureStatus::outlier:
      return 1;
    case FeatureStatus::high_innovation_inlier:
      return 2;
    default:
      return 3;
  }
}

/// The ellipse (z − ĥ)ᵀ S⁻¹ (z − ĥ) = gate around ĥ, in the scaled image.
void draw_search_ellipse(cv::Mat& image, const FeatureRecord& feature, double gate, int scale,
                         const cv::Scalar& color) {
  const Eigen::SelfAdjointEigenSolver<Mat2> eigen(feature.S);
  if (eigen.info() != Eigen::Success || !eigen.eigenvalues().allFinite()) {
    return;
  }
  // Semi-axes √(gate λ) along the eigenvectors; capped at the image's size so a feature of a
  // new filter process (huge S) still draws quickly.
  const double cap = static_cast<double>(image.cols + image.rows);
  const auto semi_axis = [&](int i) {
    return std::min(cap, std::sqrt(gate * std::max(0.0, eigen.eigenvalues()(i))) * scale);
  };
  const Vec2 major = eigen.eigenvectors().col(1);
  const double angle_deg = std::atan2(major.y(), major.x()) * 180.0 / std::numbers::pi;
  constexpr double kFixed = 1 << kEllipseShiftBits;
  const cv::Point2d centre = scaled(feature.predicted_pixel, scale);
  cv::ellipse(image,
              cv::Point(static_cast<int>(std::lround(centre.x * kFixed)),
                        static_cast<int>(std::lround(centre.y * kFixed))),
              cv::Size(static_cast<int>(std::lround(semi_axis(1) * kFixed)),
                       static_cast<int>(std::lround(semi_axis(0) * kFixed))),
              angle_deg, 0.0, 360.0, color, 1, cv::LINE_8, kEllipseShiftBits);
}

void draw_image_marks(cv::Mat& image, const pipeline::StepResult& step, double gate, int scale) {
  if (!step.filter) {  // vro: its inliers
    for (const Vec2& pixel : step.vro_inlier_pixels) {
      draw_plus(image, scaled(pixel, scale), kPlusHalfSize, kMapFeatureColor);
    }
    return;
  }
  std::vector<const FeatureRecord*> predicted;
  for (const FeatureRecord& f : step.filter->features) {
    if (f.status != FeatureStatus::not_predicted) {
      predicted.push_back(&f);
    }
  }
  std::stable_sort(predicted.begin(), predicted.end(), [](const auto* a, const auto* b) {
    return draw_rank(a->status) < draw_rank(b->status);
  });
  for (const FeatureRecord* f : predicted) {
    const cv::Scalar color = status_color(f->status);
    draw_search_ellipse(image, *f, gate, scale, color);
    draw_plus(image, scaled(f->predicted_pixel, scale), kPlusHalfSize, color);
  }
}

std::string formatted(const char* format, auto... values) {
  std::array<char, 160> text{};
  std::snprintf(text.data(), text.size(), format, values...);
  return text.data();
}

/// A row of coloured '+' marks with their labels.
void draw_key(cv::Mat& panel, int baseline, const std::vector<LegendEntry>& entries) {
  int x = 10;
  for (const LegendEntry& e : entries) {
    if (e.mark == LegendMark::circle) {
      cv::circle(panel, {x + 4, baseline - 4}, 5, e.color, 1, cv::LINE_AA);
    } else if (e.mark == LegendMark::line) {
      cv::line(panel, {x - 1, baseline - 4}, {x + 9, baseline - 4}, e.color, 2);
    } else {
      draw_plus(panel, {x + 4.0, baseline - 4.0}, 4, e.color);
    }
    draw_text(panel, e.label, {x + 14, baseline}, kTextColor, 0.42);
    int unused = 0;
    x += 28 + cv::getTextSize(e.label, cv::FONT_HERSHEY_SIMPLEX, 0.42, 1, &unused).width;
  }
}

void draw_figures(cv::Mat& panel, std::size_t frame_index, const pipeline::StepResult& step,
                  const RunTrack& track) {
  int y = kLineHeight;
  const auto line = [&](const std::string& text, const cv::Scalar& color = kTextColor,
                        int thickness = 1) {
    draw_text(panel, text, {10, y}, color, 0.5, thickness);
    y += kLineHeight;
  };
  line(step.filter ? formatted("frame %zu   t = %.2f s   resets so far: %zu", frame_index,
                               step.timestamp, track.resets().size())
                   : formatted("frame %zu   t = %.2f s", frame_index, step.timestamp));
  if (const auto& filter = step.filter) {
    line(formatted("map %zu  visible %zu  ICM %zu  LII %zu  HII %zu", filter->map_size,
                   filter->predicted_visible, filter->icms, filter->liis, filter->hiis));
    line(filter->tested ? formatted("pass ratio %.2f (%zu stable features)", filter->pass_ratio,
                                    filter->stable_features)
                        : std::string("no consistency test at this step"));
  } else {
    line(formatted("VRO: %zu inliers of %zu matches", step.inliers, step.matches));
    line("");
  }
  if (step.filter && step.filter->reset) {
    line("RESET (" + step.filter->reset_reason + ")", kResetColor, 2);
  } else if (step.vro_failed) {
    line("VRO failed: " + step.vro_status, kResetColor, 2);
  } else if (!step.loops_accepted.empty()) {
    line(formatted("LOOP ACCEPTED (%zu so far)", track.loops().size()), kLoopColor, 2);
  } else {
    line("");
  }
  if (step.filter) {
    draw_key(panel, y,
             {{"unmatched", kUnmatchedColor, LegendMark::plus},
              {"LII", kLowInnovationInlierColor, LegendMark::plus},
              {"HII", kHighInnovationInlierColor, LegendMark::plus},
              {"outlier", kOutlierColor, LegendMark::plus}});
    y += kLineHeight;
    std::vector<LegendEntry> marks = {{"map feature", kMapFeatureColor, LegendMark::plus},
                                      {"reset", kResetColor, LegendMark::circle}};
    if (!track.loops().empty()) {
      marks.push_back({"loop", kLoopColor, LegendMark::line});
    }
    draw_key(panel, y, marks);
  } else {
    draw_key(panel, y, {{"VRO inlier", kMapFeatureColor, LegendMark::plus}});
  }
}

void draw_trajectory(cv::Mat& panel, const cv::Rect& area, const pipeline::StepResult& step,
                     const RunTrack& track) {
  constexpr PlotView kView = PlotView::top_down;
  std::vector<Vec2> path;
  path.reserve(track.positions().size());
  Bounds2 bounds;
  for (const Vec3& p : track.positions()) {
    path.push_back(view_coordinates(p, kView));
    bounds.extend(path.back());
  }
  std::vector<Vec2> features;
  if (step.filter) {
    for (const FeatureRecord& f : step.filter->features) {
      features.push_back(view_coordinates(f.p_world_feature, kView));
      bounds.extend(features.back());
    }
  }
  const PlotArea plot(area, bounds, true);
  plot.draw_axes(panel, x_axis_label(kView), y_axis_label(kView));
  plot.draw_path(panel, path, kGroundTruthColor, 1);
  cv::Mat inside = panel(plot.inner());
  const cv::Point2d origin(plot.inner().x, plot.inner().y);
  for (const Vec2& f : features) {
    draw_plus(inside, plot.to_canvas(f) - origin, 3, kMapFeatureColor);
  }
  for (const TrackLoop& loop : track.loops()) {
    cv::line(inside, plot.to_canvas(path[loop.earlier]) - origin,
             plot.to_canvas(path[loop.later]) - origin, kLoopColor, 2);
  }
  for (const std::size_t i : track.resets()) {
    const cv::Point2d c = plot.to_canvas(path[i]) - origin;
    cv::circle(inside, {static_cast<int>(std::lround(c.x)), static_cast<int>(std::lround(c.y))}, 6,
               kResetColor, 1, cv::LINE_AA);
  }
  // The camera now, and where it looks (its optical axis in the plane).
  const cv::Point2d now = plot.to_canvas(view_coordinates(step.T_world_cam.t, kView)) - origin;
  const Vec2 axis = view_coordinates(core::rotate(step.T_world_cam.q, Vec3::UnitZ()), kView);
  const cv::Point here(static_cast<int>(std::lround(now.x)), static_cast<int>(std::lround(now.y)));
  cv::circle(inside, here, 4, kGroundTruthColor, cv::FILLED, cv::LINE_AA);
  if (axis.norm() > 1e-6) {
    const Vec2 d = axis.normalized() * 18.0;
    cv::arrowedLine(inside, here,
                    {static_cast<int>(std::lround(now.x + d.x())),
                     static_cast<int>(std::lround(now.y - d.y()))},
                    kGroundTruthColor, 1, cv::LINE_AA, 0, 0.3);
  }
}

}  // namespace

void validate(const OverlayConfig& config) {
  require_config(config.image_scale >= 0 && config.image_scale <= 16, "overlay.image_scale",
                 "in [0, 16] (0 = auto)", config.image_scale);
  require_config(config.min_image_height > 0 && config.min_image_height <= 4096,
                 "overlay.min_image_height", "in (0, 4096]", config.min_image_height);
  require_config(config.gate_probability > 0.0 && config.gate_probability < 1.0,
                 "overlay.gate_probability", "in (0, 1)", config.gate_probability);
}

void RunTrack::add(const pipeline::StepResult& step) {
  if (step.filter && step.filter->reset) {
    resets_.push_back(positions_.size());
  }
  positions_.push_back(step.T_world_cam.t);
  const std::size_t later = positions_.size() - 1;
  for (const std::size_t earlier : step.loops_accepted) {
    if (earlier < later) {
      loops_.push_back({earlier, later});
    }
  }
}

cv::Mat render_overlay(std::size_t frame_index, const pipeline::StepResult& step,
                       const io::Frame& frame, const RunTrack& track, const OverlayConfig& config) {
  validate(config);
  if (frame.intensity.empty()) {
    throw InputError("render_overlay: the frame has no intensity image");
  }
  const int scale = image_scale(frame.intensity.rows, config);
  cv::Mat grey_bgr, image;
  cv::cvtColor(frontend::to_detector_image(frame, config.intensity), grey_bgr, cv::COLOR_GRAY2BGR);
  cv::resize(grey_bgr, image, {}, scale, scale, scale > 1 ? cv::INTER_LINEAR : cv::INTER_NEAREST);
  draw_image_marks(image, step, core::chi_square_quantile(config.gate_probability, 2.0), scale);

  const int height = even_up(std::max(image.rows, 360));
  const int panel_width = even_up(std::max(height, 420) + image.cols) - image.cols;
  cv::Mat canvas(height, image.cols + panel_width, CV_8UC3, kBackgroundColor);
  image.copyTo(canvas(cv::Rect(0, 0, image.cols, image.rows)));
  cv::Mat panel = canvas(cv::Rect(image.cols, 0, panel_width, height));
  draw_figures(panel, frame_index, step, track);
  const int plot_top = kTextLines * kLineHeight + 4;
  draw_trajectory(panel, cv::Rect(0, plot_top, panel_width, height - plot_top), step, track);
  return canvas;
}

}  // namespace ekfslam::viz
