#pragma once
// The robot's closed loop: a smooth closed curve on the ground, scaled to an exact length,
// driven at constant speed; the camera pose follows the terrain under the wheels (6-DOF).
// The last frame is at arc length = loop length, so the loop returns exactly to its start.

#include <vector>

#include "ekfslam/core/pose.hpp"
#include "ekfslam/core/types.hpp"
#include "ekfslam/io/trajectory.hpp"
#include "ekfslam/sim/terrain.hpp"

namespace ekfslam::sim {

/// A closed curve in the ground (X–Z) plane, starting at the origin heading +Z.
class LoopPath {
 public:
  /// Polar curve r(θ) = 1 + Σ a_k cos(kθ + φ_k) (a "blob") or, with `superellipse_exponent`
  /// > 2, a rounded rectangle of aspect `aspect`; scaled so its length is `length_m`.
  struct Shape {
    double aspect = 1.0;  ///< Z extent / X extent
    double superellipse_exponent = 0.0;
    std::vector<double> harmonic_amplitudes;  ///< a_k for k = 2, 3, ...
    std::vector<double> harmonic_phases;
  };
  LoopPath(const Shape& shape, double length_m);

  double length() const { return length_; }
  /// Ground point (x, z) at arc length s ∈ [0, length] (periodic).
  Vec2 point(double s) const;
  /// Unit horizontal heading (x, z) at arc length s.
  Vec2 heading(double s) const;
  /// Smallest distance from (x, z) to the path (sampled every ~5 cm).
  double distance_to(double x, double z) const;
  /// Axis-aligned bounds of the path: min (x, z) and max (x, z).
  std::pair<Vec2, Vec2> bounds() const;

 private:
  std::vector<Vec2> samples_;  ///< equally spaced in arc length, samples_.front() = origin
  double length_ = 0.0;
};

struct RobotMount {
  double camera_height_m = 0.6;  ///< camera above the ground
  double tilt_deg = -30.0;       ///< camera pitch (negative: looking down), SPEC §1
  double wheelbase_m = 0.4;      ///< front–back wheel distance (pitch follows the ground)
  double track_m = 0.4;          ///< left–right wheel distance (roll follows the ground)
};

/// T_world_cam of the robot at arc length s on the terrain.
core::Pose robot_camera_pose(const LoopPath& path, const Terrain& terrain, const RobotMount& mount,
                             double s);
/// T_world_cam of the robot on the terrain at ground point `p` (x, z), heading along the
/// unit horizontal direction `heading` (x, z): the same pose for any path through p.
core::Pose robot_camera_pose(const Vec2& p, const Vec2& heading, const Terrain& terrain,
                             const RobotMount& mount);

/// The loop driven at `speed_mps`, one pose per frame at `fps`, the speed adjusted slightly
/// so that a whole number of frames ends exactly at the start: frames = round(L/(v/fps)) + 1.
io::Trajectory loop_trajectory(const LoopPath& path, const Terrain& terrain,
                               const RobotMount& mount, double speed_mps, double fps);

}  // namespace ekfslam::sim
