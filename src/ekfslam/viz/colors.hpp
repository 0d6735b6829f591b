#pragma once
// The colours of the drawings (OpenCV BGR order), named by what they mean.

#include <opencv2/core/types.hpp>

#include <array>
#include <cstddef>

namespace ekfslam::viz {

// The paper's Fig. 3: blue unmatched, red low-innovation inlier, pink high-innovation inlier.
inline const cv::Scalar kUnmatchedColor{255, 0, 0};
inline const cv::Scalar kLowInnovationInlierColor{0, 0, 255};
inline const cv::Scalar kHighInnovationInlierColor{180, 105, 255};  // hot pink
/// An individually compatible match that was neither an LII nor an HII.
inline const cv::Scalar kOutlierColor{0, 215, 255};  // amber
/// Map features in the trajectory panel, and VRO inliers of `vro` (red, as inliers).
inline const cv::Scalar kMapFeatureColor{0, 0, 255};
inline const cv::Scalar kResetColor{0, 140, 255};  // orange
/// An accepted loop (ekf-fr-lc): the line between its two steps' positions.
inline const cv::Scalar kLoopColor{40, 160, 40};  // green
inline const cv::Scalar kTextColor{20, 20, 20};
inline const cv::Scalar kBackgroundColor{255, 255, 255};
inline const cv::Scalar kGridColor{225, 225, 225};
inline const cv::Scalar kAxisColor{90, 90, 90};
/// Ground truth in every plot.
inline const cv::Scalar kGroundTruthColor{0, 0, 0};

/// Colour of the i-th estimated trajectory in a plot (a palette that cycles).
inline cv::Scalar path_color(std::size_t i) {
  static const std::array<cv::Scalar, 6> kPalette = {
      cv::Scalar{200, 110, 0},   // blue
      cv::Scalar{40, 40, 220},   // red
      cv::Scalar{40, 160, 40},   // green
      cv::Scalar{180, 60, 170},  // purple
      cv::Scalar{0, 140, 255},   // orange
      cv::Scalar{150, 150, 0},   // teal
  };
  return kPalette[i % kPalette.size()];
}

}  // namespace ekfslam::viz
