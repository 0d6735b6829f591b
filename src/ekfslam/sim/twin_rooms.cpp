#include "ekfslam/sim/twin_rooms.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <utility>
#include <vector>

#include "ekfslam/core/error.hpp"
#include "ekfslam/core/random.hpp"
#include "ekfslam/sim/triangle_mesh.hpp"

namespace ekfslam::sim {
namespace {

/// The path's lateral position and slope dx/dz at z: one period per room, x = 0 at the
/// doorways.
struct Weave {
  double amplitude, period, phase;
  double x(double z) const {
    return amplitude * std::sin(2.0 * std::numbers::pi * (z + phase) / period);
  }
  double slope(double z) const {
    return amplitude * 2.0 * std::numbers::pi / period *
           std::cos(2.0 * std::numbers::pi * (z + phase) / period);
  }
};

TriangleMesh moved(TriangleMesh mesh, const Vec3& d) {
  for (Vec3& v : mesh.vertices) {
    v += d;
  }
  return mesh;
}

struct Part {
  TriangleMesh mesh;
  Material material;
};

/// A wall across the rooms at z with a doorway centred on x = 0.
std::vector<Part> door_wall(const TwinRoomsConfig& c, double z, const Material& wall) {
  const double half_w = 0.5 * c.room_width_m, half_door = 0.5 * c.door_width_m;
  const double top = -2.5, t = 0.1, bottom = 0.1;
  return {
      {box_mesh(Vec3(-half_w - t, top, z - 0.5 * t), Vec3(-half_door, bottom, z + 0.5 * t)), wall},
      {box_mesh(Vec3(half_door, top, z - 0.5 * t), Vec3(half_w + t, bottom, z + 0.5 * t)), wall},
      {box_mesh(Vec3(-half_door, top, z - 0.5 * t), Vec3(half_door, -c.door_height_m, z + 0.5 * t)),
       wall}};
}

void check(const TwinRoomsConfig& c) {
  require_config(c.room_length_m > 0.0, "twin rooms: room_length_m", "> 0", c.room_length_m);
  require_config(c.room_width_m > 1.0, "twin rooms: room_width_m", "> 1", c.room_width_m);
  require_config(c.start_margin_m > 0.3 && c.start_margin_m < c.room_length_m,
                 "twin rooms: start_margin_m", "in (0.3, room_length_m)", c.start_margin_m);
  require_config(c.door_width_m > c.mount.track_m && c.door_width_m < c.room_width_m,
                 "twin rooms: door_width_m", "wider than the track, narrower than the room",
                 c.door_width_m);
  require_config(c.door_height_m > c.mount.camera_height_m && c.door_height_m < 2.5,
                 "twin rooms: door_height_m", "above the camera, below the walls (2.5 m)",
                 c.door_height_m);
  require_config(c.weave_m >= 0.0 && c.weave_m < 0.5 * c.room_width_m - 0.5, "twin rooms: weave_m",
                 "in [0, room_width_m / 2 - 0.5]", c.weave_m);
  require_config(
      c.distance_into_b_m > 0.0 && c.distance_into_b_m <= c.room_length_m - c.start_margin_m - 0.3,
      "twin rooms: distance_into_b_m", "in (0, room_length_m - start_margin_m - 0.3]",
      c.distance_into_b_m);
  require_config(std::isfinite(c.speed_mps) && c.speed_mps > 0.0, "twin rooms: speed", "> 0",
                 c.speed_mps);
  require_config(std::isfinite(c.fps) && c.fps > 0.0, "twin rooms: fps", "> 0", c.fps);
}

}  // namespace

TwinRooms build_twin_rooms(const TwinRoomsConfig& c) {
  check(c);
  core::RandomSource rng(c.scene_seed);
  TwinRooms rooms;
  const double L = c.room_length_m, half_w = 0.5 * c.room_width_m;
  const double z0 = -c.start_margin_m, z1 = z0 + L;  // room A
  rooms.room_offset = Vec3(0.0, 0.0, L);
  rooms.room_b_start_z = z1;
  const Weave weave{c.weave_m, L, c.start_margin_m};

  // Sand bags under mats, in room A, and their copies a room before and after each: the
  // relief is periodic over both rooms, so B's floor is A's and the robot rolls alike.
  const int bags = static_cast<int>(c.room_width_m * L / 2.0);
  for (int i = 0; i < bags; ++i) {
    const Terrain::Bump bump{rng.uniform(-half_w, half_w),
                             rng.uniform(z0, z1),
                             rng.uniform(0.2, 0.35),
                             rng.uniform(0.1, 0.15),
                             rng.uniform(0.0, std::numbers::pi),
                             rng.uniform(0.04, 0.1)};
    for (int k = -1; k <= 2; ++k) {
      Terrain::Bump copy = bump;
      copy.z += k * L;
      rooms.terrain.add_bump(copy);
    }
  }

  // Room A's surfaces.
  std::vector<Part> room;
  const auto elevation = [&](double x, double z) { return rooms.terrain.elevation(x, z); };
  room.push_back({heightfield_mesh(elevation, -half_w, half_w, z0, z1, 0.04),
                  Material{0.45, 0.7, rng.engine()()}});
  const Material wall{0.7, 0.35, rng.engine()()};
  const double top = -2.5, t = 0.1;
  room.push_back({box_mesh(Vec3(-half_w - t, top, z0), Vec3(-half_w, 0.1, z1)), wall});
  room.push_back({box_mesh(Vec3(half_w, top, z0), Vec3(half_w + t, 0.1, z1)), wall});
  const std::vector<Part> doors = door_wall(c, z0, wall);
  room.insert(room.end(), doors.begin(), doors.end());
  // Furniture-sized boxes off the path and the doorways.
  for (int placed = 0, tries = 0; placed < 6 && tries < 500; ++tries) {
    const double sx = rng.uniform(0.3, 0.8), sz = rng.uniform(0.3, 0.8), sy = rng.uniform(0.4, 1.0);
    const double cx = rng.uniform(-half_w + 0.5 * sx, half_w - 0.5 * sx);
    const double cz = rng.uniform(z0 + 0.5 * sz + 0.1, z1 - 0.5 * sz - 0.1);
    const Material material{rng.uniform(0.3, 0.8), rng.uniform(0.3, 0.7), rng.engine()()};
    if (std::abs(cx - weave.x(cz)) < 0.7 + 0.5 * std::hypot(sx, sz)) {
      continue;
    }
    const double base = -rooms.terrain.elevation(cx, cz) + 0.05;
    room.push_back({box_mesh(Vec3(cx - 0.5 * sx, base - sy, cz - 0.5 * sz),
                             Vec3(cx + 0.5 * sx, base, cz + 0.5 * sz)),
                    material});
    ++placed;
  }

  // Room A, room B (A moved, its textures with it), and the doorway wall that ends B.
  for (int k = 0; k <= 1; ++k) {
    const Vec3 d = k * rooms.room_offset;
    for (const Part& part : room) {
      Material material = part.material;
      material.texture_origin = d;
      rooms.scene.add(moved(part.mesh, d), material);
    }
  }
  const Vec3 end = 2.0 * rooms.room_offset;
  for (const Part& part : doors) {
    Material material = part.material;
    material.texture_origin = end;
    rooms.scene.add(moved(part.mesh, end), material);
  }
  rooms.scene.commit();

  // The drive at constant speed along the weave, from z = 0 to L + distance_into_b_m.
  const double z_end = L + c.distance_into_b_m;
  constexpr double kDz = 0.001;
  std::vector<double> zs, arc;
  for (double z = 0.0, s = 0.0; z <= z_end + 0.5 * kDz; z += kDz) {
    if (!zs.empty()) {
      s += std::hypot(kDz, weave.x(z) - weave.x(zs.back()));
    }
    zs.push_back(std::min(z, z_end));
    arc.push_back(s);
  }
  const double length = arc.back();
  const int steps = std::max(1, static_cast<int>(std::lround(length * c.fps / c.speed_mps)));
  std::size_t j = 0;
  for (int k = 0; k <= steps; ++k) {
    const double target = length * k / steps;
    while (j + 2 < arc.size() && arc[j + 1] < target) {
      ++j;
    }
    const double span = arc[j + 1] - arc[j];
    const double f = span > 0.0 ? std::clamp((target - arc[j]) / span, 0.0, 1.0) : 0.0;
    const double z = zs[j] + f * (zs[j + 1] - zs[j]);
    const Vec2 p(weave.x(z), z);
    const Vec2 heading = Vec2(weave.slope(z), 1.0).normalized();
    rooms.trajectory.push_back({k / c.fps, robot_camera_pose(p, heading, rooms.terrain, c.mount)});
  }
  return rooms;
}

}  // namespace ekfslam::sim
