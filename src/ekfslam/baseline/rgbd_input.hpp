#pragma once
// A frame as OpenCV's rgbd odometry reads it: an 8-bit grey image, a z-depth image in
// metres and a distortion-free pinhole camera matrix.
//
//   grey      8-bit intensity as is; 16-bit amplitude through the detector's mapping
//             (frontend::to_detector_image, features.intensity_*), as our VRO sees it
//   depth     z of each pixel's 3-D point: the sensor's own point where the frame has them
//             (SR4000), else z depth as is or radial range · z of the pixel's unit ray (ToF);
//             0 where the pixel is unusable for our VRO too (invalid range or sensor point,
//             confidence below features.min_confidence_ratio · the frame's maximum)
//   camera    fx, fy, cx, cy of the frame's camera. cv::rgbd has no distortion model, so
//             when the camera has distortion both images are resampled onto the ideal pinhole
//             grid of the same matrix (grey bilinear, depth nearest neighbour: a pixel's z
//             does not change when only its pixel moves, and depths are never blended).

#include <opencv2/core/mat.hpp>

#include "ekfslam/camera/pinhole_camera.hpp"
#include "ekfslam/frontend/feature_extractor.hpp"
#include "ekfslam/io/frame.hpp"

namespace ekfslam::baseline {

struct RgbdImages {
  cv::Mat grey;   ///< CV_8UC1
  cv::Mat depth;  ///< CV_32FC1, z [m], 0 where unusable
};

class RgbdInputConverter {
 public:
  /// For frames of `camera`; `intensity` and `min_confidence_ratio` as the features config.
  RgbdInputConverter(const camera::PinholeCamera& camera,
                     const frontend::IntensityMapping& intensity, double min_confidence_ratio);

  /// Throws InputError for a malformed frame or one whose image size differs from the
  /// camera's.
  RgbdImages convert(const io::Frame& frame);

  /// The 3×3 CV_64FC1 camera matrix of the converted images.
  const cv::Mat& camera_matrix() const { return camera_matrix_; }

 private:
  /// z of the unit ray through each pixel (0 where the pixel cannot be undistorted);
  /// computed on the first radial frame without sensor points.
  const cv::Mat& z_per_radial_range();

  camera::PinholeCamera camera_;
  frontend::IntensityMapping intensity_;
  double min_confidence_ratio_;
  cv::Mat camera_matrix_;
  cv::Mat undistort_map_x_, undistort_map_y_;  ///< empty without distortion
  cv::Mat z_per_radial_range_;
};

}  // namespace ekfslam::baseline
