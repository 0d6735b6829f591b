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
  /// of its width, has no texture: floor, walls and boxes there have Material::contrast 0,
  /// so a stretch of the loop sees little more than the shading of the relief. 0 (the
  /// paper's scenarios): textured everywhere.
  double untextured_fraction = 0.0;
};

/// The paper's eight scenarios, in Table I order.
const std::vector<Scenario>& scenarios();
/// The stress suite's own scenes: stress-lowtexture (paper-indoor-7's room with its far 40 %
/// untextured) and stress-fastturn (a 12 m loop with tight corners).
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
