#pragma once
// Fits a pinhole + distortion camera model to a sensor's own per-pixel 3-D points (as the
// SR4000 delivers them), so that the model reproduces the sensor's pixel grid.
//
// 1. Linear least squares for u = fx·X/Z + cx and v = fy·Y/Z + cy over the valid pixels.
// 2. Levenberg–Marquardt over (fx, fy, cx, cy, k1, k2, p1, p2) from there, then with k3
//    too, with the analytic derivatives of the model of camera/pinhole_camera.hpp with
//    respect to the intrinsics. k3 is kept only when it lowers the rms by more than 5 %;
//    the refined model only when it lowers the rms of the linear fit.
// Residuals are rms per pixel coordinate (u and v residuals pooled).

#include <cstddef>
#include <string>

#include <opencv2/core/mat.hpp>

#include "ekfslam/camera/pinhole_camera.hpp"

namespace ekfslam::io {

struct CameraFit {
  camera::CameraIntrinsics intrinsics;  ///< the chosen model (width/height = the grid's)
  camera::CameraIntrinsics pinhole;     ///< the linear pinhole fit (no distortion)
  double rms_px = 0.0;                  ///< rms pixel residual of the chosen model
  double pinhole_rms_px = 0.0;          ///< rms pixel residual of the linear pinhole fit
  bool distortion = false;              ///< whether the distortion refinement was kept
  std::size_t pixel_count = 0;          ///< valid pixels used
};

/// `points`: CV_32FC3 camera-frame points (x right, y down, z forward) per pixel; pixels
/// with non-finite values or z ≤ min_z are ignored. Throws InputError naming `source_name`
/// when fewer than 100 pixels are usable or the fit is degenerate.
CameraFit fit_camera_to_points(const cv::Mat& points, const std::string& source_name,
                               double min_z = 0.05);

/// Rms pixel residual of a camera model on the same points, through PinholeCamera::project.
double camera_rms_residual(const camera::PinholeCamera& camera, const cv::Mat& points,
                           double min_z = 0.05);

/// "fx=… fy=… cx=… cy=… k1=… k2=… p1=… p2=… k3=…", for camera_source() texts.
std::string describe_intrinsics(const camera::CameraIntrinsics& intrinsics);

}  // namespace ekfslam::io
