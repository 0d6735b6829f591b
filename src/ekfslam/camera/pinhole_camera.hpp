#pragma once
// Pinhole camera with Brown–Conrady (radial k1 k2 k3, tangential p1 p2) distortion.
// Camera frame: x right, y down, z forward (optical axis). Pixels: u right, v down,
// (0, 0) the centre of the top-left pixel.
//
//   normalized  x' = X/Z, y' = Y/Z,  r² = x'² + y'²
//   distorted   x'' = x'(1 + k1 r² + k2 r⁴ + k3 r⁶) + 2 p1 x'y' + p2 (r² + 2x'²)
//               y'' = y'(1 + k1 r² + k2 r⁴ + k3 r⁶) + p1 (r² + 2y'²) + 2 p2 x'y'
//   pixel       u = fx x'' + cx,  v = fy y'' + cy
// (OpenCV's convention for the same five coefficients.)

#include <optional>

#include "ekfslam/core/types.hpp"

namespace ekfslam::camera {

/// What a range image holds per pixel.
enum class RangeType {
  radial,   ///< distance from the optical centre along the pixel's ray (ToF cameras)
  z_depth,  ///< the point's z coordinate in the camera frame (Kinect-style depth)
};

struct CameraIntrinsics {
  int width = 0;   ///< pixels
  int height = 0;  ///< pixels
  double fx = 0.0, fy = 0.0, cx = 0.0, cy = 0.0;
  double k1 = 0.0, k2 = 0.0, p1 = 0.0, p2 = 0.0, k3 = 0.0;
};

/// Throws ekfslam::InputError naming the offending field when the intrinsics are
/// unusable (non-positive size or focal length, non-finite values).
void validate(const CameraIntrinsics& intrinsics);

class PinholeCamera {
 public:
  /// Validates the intrinsics (see validate()).
  explicit PinholeCamera(const CameraIntrinsics& intrinsics);

  const CameraIntrinsics& intrinsics() const { return intrinsics_; }
  int width() const { return intrinsics_.width; }
  int height() const { return intrinsics_.height; }
  bool has_distortion() const;

  /// Pixel of a camera-frame point, with d(pixel)/d(point) (2×3).
  /// std::nullopt when the point is not in front of the camera (Z ≤ 1e-9) or lies beyond
  /// the fold of the distortion (where its Jacobian stops being positive definite, the
  /// model would map the ray back towards the image centre).
  std::optional<Vec2> project(const Vec3& p_cam, Mat23* J_pixel_point = nullptr) const;

  /// Whether a pixel lies inside the image (with an optional margin in pixels):
  /// -0.5 + margin ≤ u ≤ width - 0.5 - margin, and the same for v with height.
  bool in_image(const Vec2& pixel, double margin = 0.0) const;

  /// Applies the distortion to a normalized point (x', y') → (x'', y''),
  /// with its 2×2 Jacobian.
  Vec2 distort(const Vec2& normalized, Mat2* J_distorted_normalized = nullptr) const;

  /// Inverts distort() iteratively (Gauss–Newton), to 1e-9 px at the pixel.
  /// std::nullopt when it does not converge (far outside the calibrated field), or when the
  /// root it reaches lies past a fold of the distortion (Jacobian not positive definite there).
  std::optional<Vec2> undistort(const Vec2& distorted) const;

  /// Undistorted normalized coordinates (x', y') of a pixel; std::nullopt as undistort().
  std::optional<Vec2> pixel_to_normalized(const Vec2& pixel) const;

  /// Camera-frame point of a pixel at a given range (radial distance or z depth),
  /// with d(point)/d(u, v, range) (3×3). std::nullopt when range ≤ 0, non-finite, or the
  /// pixel cannot be undistorted.
  std::optional<Vec3> back_project(const Vec2& pixel, double range, RangeType range_type,
                                   Mat3* J_point_uvr = nullptr) const;

 private:
  CameraIntrinsics intrinsics_;
};

}  // namespace ekfslam::camera
