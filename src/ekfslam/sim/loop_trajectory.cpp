#include "ekfslam/sim/loop_trajectory.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "ekfslam/core/error.hpp"
#include "ekfslam/core/quaternion.hpp"

namespace ekfslam::sim {
namespace {

/// The unscaled curve at parameter θ (counter-clockwise seen from above is not implied:
/// the curve starts at θ = 0 on +X and moves towards +Z).
Vec2 curve(const LoopPath::Shape& shape, double theta) {
  const double c = std::cos(theta), s = std::sin(theta);
  if (shape.superellipse_exponent > 2.0) {
    const double e = 2.0 / shape.superellipse_exponent;
    return Vec2(std::copysign(std::pow(std::abs(c), e), c),
                shape.aspect * std::copysign(std::pow(std::abs(s), e), s));
  }
  double r = 1.0;
  for (std::size_t k = 0; k < shape.harmonic_amplitudes.size(); ++k) {
    const double phase = k < shape.harmonic_phases.size() ? shape.harmonic_phases[k] : 0.0;
    r += shape.harmonic_amplitudes[k] * std::cos(static_cast<double>(k + 2) * theta + phase);
  }
  return Vec2(r * c, shape.aspect * r * s);
}

}  // namespace

LoopPath::LoopPath(const Shape& shape, double length_m) : length_(length_m) {
  require_config(std::isfinite(length_m) && length_m > 0.0, "loop length", "> 0", length_m);
  // Dense polyline of the unscaled curve and its cumulative length.
  constexpr int kDense = 20000;
  std::vector<Vec2> dense(kDense + 1);
  std::vector<double> cumulative(kDense + 1, 0.0);
  for (int i = 0; i <= kDense; ++i) {
    dense[i] = curve(shape, 2.0 * std::numbers::pi * i / kDense);
    if (i > 0) {
      cumulative[i] = cumulative[i - 1] + (dense[i] - dense[i - 1]).norm();
    }
  }
  const double scale = length_m / cumulative.back();
  const Vec2 origin = dense.front();
  // Resample at equal arc length (~1 cm).
  const int n = std::max(64, static_cast<int>(std::ceil(length_m / 0.01)));
  samples_.resize(static_cast<std::size_t>(n));
  std::size_t j = 0;
  for (int i = 0; i < n; ++i) {
    const double target = cumulative.back() * i / n;
    while (j + 1 < cumulative.size() && cumulative[j + 1] < target) {
      ++j;
    }
    const double span = cumulative[j + 1] - cumulative[j];
    const double f = span > 0.0 ? (target - cumulative[j]) / span : 0.0;
    samples_[static_cast<std::size_t>(i)] =
        scale * ((dense[j] + f * (dense[j + 1] - dense[j])) - origin);
  }
}

Vec2 LoopPath::point(double s) const {
  const double n = static_cast<double>(samples_.size());
  double u = std::fmod(s / length_, 1.0);
  if (u < 0.0) {
    u += 1.0;
  }
  const double x = u * n;
  const auto i = static_cast<std::size_t>(std::floor(x)) % samples_.size();
  const std::size_t k = (i + 1) % samples_.size();
  const double f = x - std::floor(x);
  return samples_[i] + f * (samples_[k] - samples_[i]);
}

Vec2 LoopPath::heading(double s) const {
  constexpr double ds = 0.05;
  return (point(s + ds) - point(s - ds)).normalized();
}

double LoopPath::distance_to(double x, double z) const {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < samples_.size(); i += 5) {
    best = std::min(best, (samples_[i] - Vec2(x, z)).norm());
  }
  return best;
}

std::pair<Vec2, Vec2> LoopPath::bounds() const {
  Vec2 lo = samples_.front(), hi = samples_.front();
  for (const Vec2& p : samples_) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  return {lo, hi};
}

core::Pose robot_camera_pose(const LoopPath& path, const Terrain& terrain, const RobotMount& mount,
                             double s) {
  return robot_camera_pose(path.point(s), path.heading(s), terrain, mount);
}

core::Pose robot_camera_pose(const Vec2& p, const Vec2& f, const Terrain& terrain,
                             const RobotMount& mount) {
  const Vec2 right(f.y(), -f.x());  // X right, Z forward, Y down
  const auto ground = [&](const Vec2& q) {
    return Vec3(q.x(), -terrain.elevation(q.x(), q.y()), q.y());
  };
  const double half_base = 0.5 * mount.wheelbase_m, half_track = 0.5 * mount.track_m;
  // Body axes from the wheel contact points: forward follows the pitch of the ground under
  // the wheelbase, right follows its roll under the track.
  const Vec3 forward = (ground(p + half_base * f) - ground(p - half_base * f)).normalized();
  const Vec3 rightward = (ground(p + half_track * right) - ground(p - half_track * right));
  Vec3 down = forward.cross(rightward).normalized();  // y = z × x
  const Vec3 x_axis = down.cross(forward).normalized();
  down = forward.cross(x_axis);
  Mat3 R_world_body;
  R_world_body.col(0) = x_axis;
  R_world_body.col(1) = down;
  R_world_body.col(2) = forward;
  const Mat3 R_body_cam = core::rotation_matrix(
      core::quat_from_rotation_vector(Vec3(mount.tilt_deg * std::numbers::pi / 180.0, 0.0, 0.0)));
  core::Pose T;
  T.t = ground(p) + R_world_body * Vec3(0.0, -mount.camera_height_m, 0.0);
  T.q = core::quat_from_rotation_matrix(R_world_body * R_body_cam);
  return T;
}

io::Trajectory loop_trajectory(const LoopPath& path, const Terrain& terrain,
                               const RobotMount& mount, double speed_mps, double fps) {
  require_config(std::isfinite(speed_mps) && speed_mps > 0.0, "speed", "> 0", speed_mps);
  require_config(std::isfinite(fps) && fps > 0.0, "fps", "> 0", fps);
  const int steps = std::max(1, static_cast<int>(std::lround(path.length() * fps / speed_mps)));
  io::Trajectory trajectory;
  for (int k = 0; k <= steps; ++k) {
    const double s = path.length() * k / steps;
    trajectory.push_back({k / fps, robot_camera_pose(path, terrain, mount, s)});
  }
  return trajectory;
}

}  // namespace ekfslam::sim
