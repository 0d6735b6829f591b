#include "ekfslam/camera/pinhole_camera.hpp"

#include <cmath>
#include <sstream>
#include <string>

#include <Eigen/LU>

#include "ekfslam/core/error.hpp"

namespace ekfslam::camera {
namespace {

/// Points closer to the image plane than this are "not in front of the camera" (m).
constexpr double kMinDepth = 1e-9;
/// undistort(): reprojection error at which the iteration stops (pixels).
constexpr double kUndistortTolerancePx = 1e-9;
/// undistort(): iteration cap.
constexpr int kUndistortMaxIterations = 50;
/// undistort(): step halvings tried when a Newton step does not reduce the residual.
constexpr int kUndistortMaxHalvings = 10;

void require(bool ok, const char* field, const std::string& requirement, double value) {
  if (ok) {
    return;
  }
  std::ostringstream message;
  message << "camera intrinsics: " << field << " must be " << requirement << " (got " << value
          << ")";
  throw InputError(message.str());
}

void require_positive(const char* field, double value) {
  require(std::isfinite(value) && value > 0.0, field, "finite and > 0", value);
}

void require_finite(const char* field, double value) {
  require(std::isfinite(value), field, "finite", value);
}

/// The reprojection error of a normalized-plane residual, in pixels.
double residual_px(const CameraIntrinsics& in, const Vec2& residual) {
  return std::hypot(in.fx * residual.x(), in.fy * residual.y());
}

/// Whether a symmetric 2×2 matrix is positive definite.
bool is_positive_definite(const Mat2& J) {
  return J(0, 0) > 0.0 && J.determinant() > 0.0;
}

}  // namespace

void validate(const CameraIntrinsics& intrinsics) {
  require(intrinsics.width > 0, "width", "> 0", intrinsics.width);
  require(intrinsics.height > 0, "height", "> 0", intrinsics.height);
  require_positive("fx", intrinsics.fx);
  require_positive("fy", intrinsics.fy);
  require_finite("cx", intrinsics.cx);
  require_finite("cy", intrinsics.cy);
  require_finite("k1", intrinsics.k1);
  require_finite("k2", intrinsics.k2);
  require_finite("p1", intrinsics.p1);
  require_finite("p2", intrinsics.p2);
  require_finite("k3", intrinsics.k3);
}

PinholeCamera::PinholeCamera(const CameraIntrinsics& intrinsics) : intrinsics_(intrinsics) {
  validate(intrinsics_);
}

bool PinholeCamera::has_distortion() const {
  const CameraIntrinsics& in = intrinsics_;
  return in.k1 != 0.0 || in.k2 != 0.0 || in.p1 != 0.0 || in.p2 != 0.0 || in.k3 != 0.0;
}

std::optional<Vec2> PinholeCamera::project(const Vec3& p_cam, Mat23* J_pixel_point) const {
  if (!p_cam.allFinite() || !(p_cam.z() > kMinDepth)) {
    return std::nullopt;
  }
  const double inv_z = 1.0 / p_cam.z();
  const Vec2 normalized(p_cam.x() * inv_z, p_cam.y() * inv_z);

  Mat2 J_distorted_normalized;
  const Vec2 distorted = distort(normalized, &J_distorted_normalized);
  // Beyond the fold of the distortion polynomial the model maps rays back towards the image
  // centre: such a point is not imaged by the calibrated lens.
  if (!is_positive_definite(J_distorted_normalized)) {
    return std::nullopt;
  }
  const CameraIntrinsics& in = intrinsics_;
  const Vec2 pixel(in.fx * distorted.x() + in.cx, in.fy * distorted.y() + in.cy);

  if (J_pixel_point) {
    // d(x', y')/d(X, Y, Z) for x' = X/Z, y' = Y/Z.
    Mat23 J_normalized_point;
    J_normalized_point << inv_z, 0.0, -normalized.x() * inv_z,  //
        0.0, inv_z, -normalized.y() * inv_z;
    const Mat2 J_pixel_distorted = Vec2(in.fx, in.fy).asDiagonal();
    *J_pixel_point = J_pixel_distorted * J_distorted_normalized * J_normalized_point;
  }
  return pixel;
}

bool PinholeCamera::in_image(const Vec2& pixel, double margin) const {
  // Pixel (0, 0) covers [-0.5, 0.5]²; the image spans [-0.5, width - 0.5] × [-0.5, height - 0.5].
  // NaN coordinates fail every comparison and are outside.
  const double w = intrinsics_.width;
  const double h = intrinsics_.height;
  return pixel.x() >= -0.5 + margin && pixel.x() <= w - 0.5 - margin &&
         pixel.y() >= -0.5 + margin && pixel.y() <= h - 0.5 - margin;
}

Vec2 PinholeCamera::distort(const Vec2& normalized, Mat2* J_distorted_normalized) const {
  const CameraIntrinsics& in = intrinsics_;
  const double x = normalized.x();
  const double y = normalized.y();
  const double r2 = x * x + y * y;
  const double radial = 1.0 + r2 * (in.k1 + r2 * (in.k2 + r2 * in.k3));

  const Vec2 distorted(x * radial + 2.0 * in.p1 * x * y + in.p2 * (r2 + 2.0 * x * x),
                       y * radial + in.p1 * (r2 + 2.0 * y * y) + 2.0 * in.p2 * x * y);

  if (J_distorted_normalized) {
    // d radial / d r², and d r² / dx = 2x, d r² / dy = 2y.
    const double dradial_dr2 = in.k1 + r2 * (2.0 * in.k2 + 3.0 * r2 * in.k3);
    const double cross = 2.0 * x * y * dradial_dr2 + 2.0 * in.p1 * x + 2.0 * in.p2 * y;
    Mat2& J = *J_distorted_normalized;
    J(0, 0) = radial + 2.0 * x * x * dradial_dr2 + 2.0 * in.p1 * y + 6.0 * in.p2 * x;
    J(0, 1) = cross;
    J(1, 0) = cross;
    J(1, 1) = radial + 2.0 * y * y * dradial_dr2 + 6.0 * in.p1 * y + 2.0 * in.p2 * x;
  }
  return distorted;
}

std::optional<Vec2> PinholeCamera::undistort(const Vec2& distorted) const {
  if (!distorted.allFinite()) {
    return std::nullopt;
  }
  // Newton on distort(x) = distorted from x = distorted, with step halving when a full step
  // does not reduce the residual. The root must lie where distort()'s Jacobian (symmetric) is
  // positive definite, as it is on the optical axis: a root past the fold of the radial
  // polynomial, where the image of the ray is mirrored, is not the pixel's ray.
  Vec2 x = distorted;
  Mat2 J;
  Vec2 residual = distort(x, &J) - distorted;
  for (int iteration = 0; iteration <= kUndistortMaxIterations; ++iteration) {
    if (residual_px(intrinsics_, residual) < kUndistortTolerancePx) {
      return is_positive_definite(J) ? std::optional<Vec2>(x) : std::nullopt;
    }
    if (iteration == kUndistortMaxIterations) {
      break;
    }
    const double det = J.determinant();
    if (!std::isfinite(det) || std::abs(det) < 1e-12) {
      return std::nullopt;
    }
    const Vec2 step = J.inverse() * residual;  // 2×2: closed-form inverse
    double scale = 1.0;
    Vec2 x_next = x - step;
    Mat2 J_next;
    Vec2 residual_next = distort(x_next, &J_next) - distorted;
    for (int halving = 0;
         halving < kUndistortMaxHalvings && !(residual_next.norm() < residual.norm()); ++halving) {
      scale *= 0.5;
      x_next = x - scale * step;
      residual_next = distort(x_next, &J_next) - distorted;
    }
    if (!residual_next.allFinite()) {
      return std::nullopt;
    }
    x = x_next;
    J = J_next;
    residual = residual_next;
  }
  return std::nullopt;
}

std::optional<Vec2> PinholeCamera::pixel_to_normalized(const Vec2& pixel) const {
  const CameraIntrinsics& in = intrinsics_;
  const Vec2 distorted((pixel.x() - in.cx) / in.fx, (pixel.y() - in.cy) / in.fy);
  return undistort(distorted);
}

std::optional<Vec3> PinholeCamera::back_project(const Vec2& pixel, double range,
                                                RangeType range_type, Mat3* J_point_uvr) const {
  if (!std::isfinite(range) || range <= 0.0) {
    return std::nullopt;
  }
  const std::optional<Vec2> normalized = pixel_to_normalized(pixel);
  if (!normalized) {
    return std::nullopt;
  }
  const Vec3 ray(normalized->x(), normalized->y(), 1.0);

  // p = range · n, with n = ray (z depth) or ray / |ray| (radial); J_n_ray = d n / d ray.
  Vec3 n = ray;
  Mat3 J_n_ray = Mat3::Identity();
  if (range_type == RangeType::radial) {
    const double length = ray.norm();
    n = ray / length;
    J_n_ray = (Mat3::Identity() - n * n.transpose()) / length;
  }
  const Vec3 p_cam = range * n;

  if (J_point_uvr) {
    // Implicit function theorem on distort(x') = ((u - cx)/fx, (v - cy)/fy):
    // d x' / d(u, v) = J_distorted_normalized⁻¹ · diag(1/fx, 1/fy).
    Mat2 J_distorted_normalized;
    distort(*normalized, &J_distorted_normalized);
    const CameraIntrinsics& in = intrinsics_;
    const Mat2 J_distorted_pixel = Vec2(1.0 / in.fx, 1.0 / in.fy).asDiagonal();
    const Mat2 J_normalized_pixel = J_distorted_normalized.inverse() * J_distorted_pixel;
    // The ray's first two components are (x', y'); its third is constant.
    J_point_uvr->leftCols<2>() = range * J_n_ray.leftCols<2>() * J_normalized_pixel;
    J_point_uvr->col(2) = n;
  }
  return p_cam;
}

}  // namespace ekfslam::camera
