#pragma once
// Two identical rooms one behind the other, and a drive through the first and then into the
// second that never comes back: a place that looks like one already seen but is not (the
// test of loop closure against false loops, docs/loop_closure.md).
//
// Room A spans z ∈ [−start_margin_m, room_length_m − start_margin_m], x ∈ ±room_width_m / 2;
// room B is room A moved by room_offset() = (0, 0, room_length_m): the same floor relief (sand
// bags under mats), the same boxes, the same walls, each surface with the same texture
// (Material::texture_origin moved with it). Each room's near wall has a doorway, and so has
// the wall that ends room B (with nothing behind it), so room B's views match room A's except
// through the doorway ahead. The robot drives along +Z weaving ±weave_m (one period per room,
// through the doorways' centres), from z = 0 through all of room A into room B for
// distance_into_b_m: every place of B it passes, A has at the same spot.

#include <cstdint>

#include "ekfslam/io/trajectory.hpp"
#include "ekfslam/sim/loop_trajectory.hpp"
#include "ekfslam/sim/ray_scene.hpp"
#include "ekfslam/sim/terrain.hpp"

namespace ekfslam::sim {

struct TwinRoomsConfig {
  double room_length_m = 3.0;  ///< along Z; room B starts where room A ends
  double room_width_m = 3.2;
  double start_margin_m = 0.6;  ///< from room A's near wall to the start
  double door_width_m = 1.2;
  double door_height_m = 2.0;
  double weave_m = 0.25;            ///< the path's lateral amplitude
  double distance_into_b_m = 1.8;   ///< the path ends this far (in z) past the start's twin
  std::uint64_t scene_seed = 4001;  ///< draws the relief, the boxes and the textures
  RobotMount mount;
  double speed_mps = 0.3;
  double fps = 10.0;
};

struct TwinRooms {
  RayScene scene;
  Terrain terrain;
  io::Trajectory trajectory;  ///< T_world_cam of every frame, at fps, from t = 0
  Vec3 room_offset;           ///< room B = room A moved by this
  double room_b_start_z = 0.0;

  /// 0 in room A, 1 in room B (by the camera's z).
  int room_of(const core::Pose& T_world_cam) const {
    return T_world_cam.t.z() < room_b_start_z ? 0 : 1;
  }
};

/// Builds the scene and the drive. Throws ConfigError for sizes that leave no room to
/// drive (a door narrower than the weave, a non-positive size, speed or frame rate).
TwinRooms build_twin_rooms(const TwinRoomsConfig& config = {});

}  // namespace ekfslam::sim
