#pragma once
// The simulated scenarios: the paper's eight loops (Table I; experiments 1–4 outdoor,
// 5–8 indoor) and their scenes. A scenario's geometry is fixed by its name; the sensor
// noise of a rendering is drawn from the seed given to simulate().

#include <string>
#include <vector>

#include "ekfslam/sim/loop_trajectory.hpp"
#include "ekfslam/sim/ray_scene.hpp"
#include "ekfslam/sim/terrain.hpp"

namespace ekfslam::sim {

enum class SceneKind { indoor, outdoor };

struct Scenario {
  std::string name;
  std::string description;
  SceneKind kind = SceneKind::indoor;
  double loop_length_m = 0.0;
  LoopPath::Shape shape;
  std::uint64_t scene_seed = 0;  ///< draws the scene's layout and textures
  double roughness = 1.0;        ///< scales the terrain's relief (outdoor) or bumps (indoor)
  /// Indoor: the part of the room at its −X end (the far side from the start), this fraction
  /// of its width, has little texture: floor, walls and boxes there keep only
  /// low_texture_contrast of their material's contrast (0: a flat albedo), so a stretch of
  /// the loop sees little more than the shading of the relief. 0 (the paper's scenarios):
  /// textured everywhere.
  double low_texture_fraction = 0.0;
  double low_texture_contrast = 0.0;  ///< the factor on Material::contrast in that part
};

/// The paper's eight scenarios, in Table I order.
const std::vector<Scenario>& scenarios();
/// The stress suite's own scenes: stress-lowtexture and stress-notexture (paper-indoor-7's
/// room with its far 40 % at half the texture contrast, or none), stress-fastturn (a 12 m
/// loop with tight corners).
const std::vector<Scenario>& stress_scenarios();
/// The scenario named `name` among scenarios() and stress_scenarios(); throws ConfigError
/// listing the known names otherwise.
const Scenario& find_scenario(const std::string& name);

/// A scenario built: its scene to ray-cast, the terrain the robot drives on, and its loop.
struct World {
  RayScene scene;
  Terrain terrain;
  LoopPath path;
};

World build_world(const Scenario& scenario);

}  // namespace ekfslam::sim
