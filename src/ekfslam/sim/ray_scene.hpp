#pragma once
// A static scene of textured triangle meshes, ray-cast with Embree 3 (one thread: the
// benchmark runs one scene per core). Build it, commit it, then cast rays from any thread.
//
//   RayScene scene;
//   scene.add(heightfield_mesh(...), Material{0.5, 0.6, seed});
//   scene.commit();
//   if (auto hit = scene.intersect(origin, direction, 10.0)) { ... hit->distance ... }
//   scene.intersect(origin, directions, 10.0, hits);  // many rays from one origin

#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <vector>

#include "ekfslam/core/types.hpp"
#include "ekfslam/sim/albedo_texture.hpp"
#include "ekfslam/sim/triangle_mesh.hpp"

namespace ekfslam::sim {

struct RayHit {
  double distance = 0.0;  ///< along the unit ray [m]
  Vec3 point;             ///< world point hit
  Vec3 normal;            ///< unit surface normal, facing the ray's origin
  const Material* material = nullptr;
};

class RayScene {
 public:
  RayScene();
  ~RayScene();
  RayScene(RayScene&&) noexcept;
  RayScene& operator=(RayScene&&) noexcept;
  RayScene(const RayScene&) = delete;
  RayScene& operator=(const RayScene&) = delete;

  /// Adds a mesh with its material; only before commit(). Empty meshes are ignored.
  void add(const TriangleMesh& mesh, const Material& material);
  /// Builds the acceleration structure. Throws ekfslam::Error when Embree fails.
  void commit();

  /// The nearest hit of the ray origin + t·direction (direction unit), t ∈ (0, max_distance].
  std::optional<RayHit> intersect(const Vec3& origin, const Vec3& direction,
                                  double max_distance) const;
  /// The nearest hits of rays from one origin, as a camera casts them: hits[k] for
  /// directions[k] (unit, or zero: no ray, no hit); hits.size() == directions.size().
  /// Neighbouring directions go through Embree as one packet of 16, which traverses the
  /// scene once for all of them: several times faster than one by one for coherent rays.
  void intersect(const Vec3& origin, std::span<const Vec3> directions, double max_distance,
                 std::span<std::optional<RayHit>> hits) const;

  std::size_t triangle_count() const { return triangles_; }

 private:
  struct Embree;
  std::unique_ptr<Embree> embree_;
  std::vector<Material> materials_;  // by Embree geometry id
  std::size_t triangles_ = 0;
  bool committed_ = false;
};

}  // namespace ekfslam::sim
