#include "ekfslam/sim/scenarios.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>

#include "ekfslam/core/error.hpp"
#include "ekfslam/core/random.hpp"

namespace ekfslam::sim {
namespace {

/// The fields every scenario has: "paper-<kind>-<number>", its description, length,
/// aspect, roughness, and a scene seed of its own.
Scenario paper_scenario(SceneKind kind, int number, double length, double aspect, double roughness,
                        const std::string& what) {
  const char* kind_name = kind == SceneKind::indoor ? "indoor" : "outdoor";
  char length_text[32];
  std::snprintf(length_text, sizeof length_text, "%.2f", length);
  Scenario s;
  s.name = std::string("paper-") + kind_name + "-" + std::to_string(number);
  s.description = std::string(kind_name) + " loop of " + length_text + " m, " + what;
  s.kind = kind;
  s.loop_length_m = length;
  s.shape.aspect = aspect;
  s.scene_seed = (kind == SceneKind::indoor ? 2000 : 1000) + static_cast<std::uint64_t>(number);
  s.roughness = roughness;
  return s;
}

Scenario outdoor(int number, double length, double aspect, std::vector<double> amplitudes,
                 std::vector<double> phases, double roughness, const std::string& what) {
  Scenario s = paper_scenario(SceneKind::outdoor, number, length, aspect, roughness, what);
  s.shape.harmonic_amplitudes = std::move(amplitudes);
  s.shape.harmonic_phases = std::move(phases);
  return s;
}

Scenario indoor(int number, double length, double aspect, double roughness,
                const std::string& what) {
  Scenario s = paper_scenario(SceneKind::indoor, number, length, aspect, roughness, what);
  s.shape.superellipse_exponent = 4.0;  // a rounded rectangle
  return s;
}

// Materials: mean albedo and texture contrast of each surface kind.
constexpr double kFloorAlbedo = 0.45, kFloorContrast = 0.7;  // outdoor mats over sand bags
constexpr double kWallAlbedo = 0.7, kWallContrast = 0.35;
constexpr double kSoilAlbedo = 0.35, kSoilContrast = 0.75;
constexpr double kRockAlbedo = 0.5, kRockContrast = 0.5;
constexpr double kShrubAlbedo = 0.3, kShrubContrast = 0.8;

/// The part of an indoor scene with little texture: x < x_max, the contrast of its
/// materials × contrast_factor. Nowhere by default.
struct LowTextureRegion {
  double x_max = -std::numeric_limits<double>::infinity();
  double contrast_factor = 1.0;

  Material applied_to(Material material) const {
    material.contrast *= contrast_factor;
    return material;
  }
};

/// The triangles of `mesh` whose centroid lies at x < x_split, and the others (both with all
/// of its vertices: the same surface, in two parts).
std::pair<TriangleMesh, TriangleMesh> split_at_x(const TriangleMesh& mesh, double x_split) {
  std::pair<TriangleMesh, TriangleMesh> parts;
  parts.first.vertices = parts.second.vertices = mesh.vertices;
  for (const auto& triangle : mesh.triangles) {
    const double x = (mesh.vertices[triangle[0]].x() + mesh.vertices[triangle[1]].x() +
                      mesh.vertices[triangle[2]].x()) /
                     3.0;
    (x < x_split ? parts.first : parts.second).triangles.push_back(triangle);
  }
  return parts;
}

/// Adds the box [lo, hi] with `material`, its part in `low` with low texture.
void add_box(RayScene& scene, const Vec3& lo, const Vec3& hi, const Material& material,
             const LowTextureRegion& low) {
  if (low.x_max <= lo.x()) {
    scene.add(box_mesh(lo, hi), material);
  } else if (low.x_max >= hi.x()) {
    scene.add(box_mesh(lo, hi), low.applied_to(material));
  } else {
    scene.add(box_mesh(lo, Vec3(low.x_max, hi.y(), hi.z())), low.applied_to(material));
    scene.add(box_mesh(Vec3(low.x_max, lo.y(), lo.z()), hi), material);
  }
}

void build_indoor(const Scenario& sc, core::RandomSource& rng, World& world) {
  const auto [lo, hi] = world.path.bounds();
  const double margin = 1.6;
  const double x0 = lo.x() - margin, x1 = hi.x() + margin;
  const double z0 = lo.y() - margin, z1 = hi.y() + margin;
  // Sand bags under the mats: elongated bumps 4–10 cm high, several on the path.
  const int bags = static_cast<int>(sc.roughness * (x1 - x0) * (z1 - z0) / 3.0);
  for (int i = 0; i < bags; ++i) {
    world.terrain.add_bump({rng.uniform(x0, x1), rng.uniform(z0, z1), rng.uniform(0.2, 0.35),
                            rng.uniform(0.1, 0.15), rng.uniform(0.0, std::numbers::pi),
                            sc.roughness * rng.uniform(0.04, 0.1)});
  }
  // Surfaces at x < low.x_max have little texture (none without low_texture_fraction).
  LowTextureRegion low;
  if (sc.low_texture_fraction > 0.0) {
    low = {x0 + sc.low_texture_fraction * (x1 - x0), sc.low_texture_contrast};
  }
  const auto elevation = [&](double x, double z) { return world.terrain.elevation(x, z); };
  const Material floor{kFloorAlbedo, kFloorContrast, rng.engine()()};
  if (low.x_max <= x0) {
    world.scene.add(heightfield_mesh(elevation, x0, x1, z0, z1, 0.04), floor);
  } else {
    const auto [low_part, textured] =
        split_at_x(heightfield_mesh(elevation, x0, x1, z0, z1, 0.04), low.x_max);
    world.scene.add(low_part, low.applied_to(floor));
    world.scene.add(textured, floor);
  }
  // Walls 2.5 m high, 10 cm thick.
  const double top = -2.5, t = 0.1;
  const Material wall{kWallAlbedo, kWallContrast, rng.engine()()};
  add_box(world.scene, Vec3(x0 - t, top, z0 - t), Vec3(x1 + t, 0.1, z0), wall, low);
  add_box(world.scene, Vec3(x0 - t, top, z1), Vec3(x1 + t, 0.1, z1 + t), wall, low);
  add_box(world.scene, Vec3(x0 - t, top, z0), Vec3(x0, 0.1, z1), wall, low);
  add_box(world.scene, Vec3(x1, top, z0), Vec3(x1 + t, 0.1, z1), wall, low);
  // Furniture-sized boxes away from the path (the robot must not drive through them).
  for (int placed = 0, tries = 0; placed < 10 && tries < 500; ++tries) {
    const double sx = rng.uniform(0.3, 1.0), sz = rng.uniform(0.3, 1.0), sy = rng.uniform(0.4, 1.1);
    const double cx = rng.uniform(x0 + sx, x1 - sx), cz = rng.uniform(z0 + sz, z1 - sz);
    if (world.path.distance_to(cx, cz) < 0.7 + std::hypot(sx, sz) * 0.5) {
      continue;
    }
    const double base = -world.terrain.elevation(cx, cz) + 0.05;
    add_box(world.scene, Vec3(cx - 0.5 * sx, base - sy, cz - 0.5 * sz),
            Vec3(cx + 0.5 * sx, base, cz + 0.5 * sz),
            Material{rng.uniform(0.3, 0.8), rng.uniform(0.3, 0.7), rng.engine()()}, low);
    ++placed;
  }
}

void build_outdoor(const Scenario& sc, core::RandomSource& rng, World& world) {
  // Hills that tilt the robot in pitch and roll, and roughness down to a few cm.
  const double r = sc.roughness;
  world.terrain.add_octave({14.0, 0.9 * r, rng.engine()()});
  world.terrain.add_octave({5.0, 0.25 * r, rng.engine()()});
  world.terrain.add_octave({1.5, 0.06 * r, rng.engine()()});
  world.terrain.add_octave({0.4, 0.015 * r, rng.engine()()});
  const auto [lo, hi] = world.path.bounds();
  const double margin = 10.0;  // the camera sees up to 10 m
  const double x0 = lo.x() - margin, x1 = hi.x() + margin;
  const double z0 = lo.y() - margin, z1 = hi.y() + margin;
  const auto elevation = [&](double x, double z) { return world.terrain.elevation(x, z); };
  world.scene.add(heightfield_mesh(elevation, x0, x1, z0, z1, 0.1),
                  Material{kSoilAlbedo, kSoilContrast, rng.engine()()});
  const double area = (x1 - x0) * (z1 - z0);
  TriangleMesh rocks, shrubs;
  const int n_rocks = static_cast<int>(area / 1.5), n_shrubs = static_cast<int>(area / 12.0);
  for (int i = 0; i < n_rocks; ++i) {
    const double radius = 0.05 + 0.35 * std::pow(rng.uniform(), 2.0);
    const double x = rng.uniform(x0, x1), z = rng.uniform(z0, z1);
    if (world.path.distance_to(x, z) < 0.45 + radius) {
      continue;
    }
    rocks.append(rock_mesh(Vec3(x, -world.terrain.elevation(x, z) - 0.2 * radius, z), radius, 0.25,
                           0.7, rng));
  }
  for (int i = 0; i < n_shrubs; ++i) {
    const double radius = rng.uniform(0.25, 0.7);
    const double x = rng.uniform(x0, x1), z = rng.uniform(z0, z1);
    if (world.path.distance_to(x, z) < 0.5 + radius) {
      continue;
    }
    shrubs.append(shrub_mesh(Vec3(x, -world.terrain.elevation(x, z), z), radius,
                             rng.uniform(0.3, 0.9), 250, 0.06, rng));
  }
  world.scene.add(rocks, Material{kRockAlbedo, kRockContrast, rng.engine()()});
  world.scene.add(shrubs, Material{kShrubAlbedo, kShrubContrast, rng.engine()()});
}

}  // namespace

const std::vector<Scenario>& scenarios() {
  static const std::vector<Scenario> all = {
      outdoor(1, 37.27, 0.8, {0.12, 0.05}, {0.3, 1.1}, 0.7, "gentle slopes"),
      outdoor(2, 39.17, 1.2, {0.08, 0.1}, {1.7, 0.4}, 1.0, "rolling hills"),
      outdoor(3, 44.53, 0.7, {0.15, 0.04, 0.03}, {2.2, 0.9, 0.1}, 1.2, "rough slopes"),
      outdoor(4, 41.28, 1.0, {0.1, 0.08}, {0.5, 2.5}, 1.4, "rough hills"),
      indoor(5, 19.72, 0.55, 0.8, "a few sand bags under mats"),
      indoor(6, 17.66, 0.7, 1.0, "sand bags under mats"),
      indoor(7, 16.45, 0.8, 1.2, "sand bags under mats, boxes"),
      indoor(8, 17.59, 0.6, 1.4, "many sand bags under mats"),
  };
  return all;
}

const std::vector<Scenario>& stress_scenarios() {
  static const std::vector<Scenario> all = [] {
    Scenario low_texture = scenarios()[6];  // paper-indoor-7: the same room and loop
    low_texture.name = "stress-lowtexture";
    low_texture.description =
        "paper-indoor-7's room and loop, the far 40 % of the room (floor, walls, boxes) with "
        "half the texture contrast";
    low_texture.low_texture_fraction = 0.4;
    low_texture.low_texture_contrast = 0.5;
    Scenario no_texture = low_texture;
    no_texture.name = "stress-notexture";
    no_texture.description =
        "paper-indoor-7's room and loop, the far 40 % of the room (floor, walls, boxes) "
        "without texture";
    no_texture.low_texture_contrast = 0.0;
    Scenario fast_turn = indoor(1, 12.0, 1.0, 1.0, "tight corners");
    fast_turn.name = "stress-fastturn";
    fast_turn.description =
        "indoor loop of 12.00 m with tight corners (a superellipse of exponent 8), sand bags "
        "under mats";
    fast_turn.shape.superellipse_exponent = 8.0;
    fast_turn.scene_seed = 3001;
    return std::vector<Scenario>{low_texture, no_texture, fast_turn};
  }();
  return all;
}

const Scenario& find_scenario(const std::string& name) {
  std::string known;
  for (const auto* list : {&scenarios(), &stress_scenarios()}) {
    for (const Scenario& s : *list) {
      if (s.name == name) {
        return s;
      }
      known += (known.empty() ? "" : ", ") + s.name;
    }
  }
  throw ConfigError("unknown scenario '" + name + "' (known: " + known + ")");
}

World build_world(const Scenario& scenario) {
  core::RandomSource rng(scenario.scene_seed);
  World world{RayScene{}, Terrain{}, LoopPath(scenario.shape, scenario.loop_length_m)};
  if (scenario.kind == SceneKind::indoor) {
    build_indoor(scenario, rng, world);
  } else {
    build_outdoor(scenario, rng, world);
  }
  world.scene.commit();
  return world;
}

}  // namespace ekfslam::sim
