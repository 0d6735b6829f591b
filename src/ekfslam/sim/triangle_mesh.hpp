#pragma once
// Triangle meshes of the simulated scenes and the builders of their shapes: a heightfield
// grid, boxes, rocks and shrubs. World frame as the SPEC's: X right, Y down, Z forward, so
// ground elevation e (up) sits at y = −e.

#include <array>
#include <cstdint>
#include <functional>
#include <vector>

#include "ekfslam/core/random.hpp"
#include "ekfslam/core/types.hpp"

namespace ekfslam::sim {

struct TriangleMesh {
  std::vector<Vec3> vertices;
  std::vector<std::array<std::uint32_t, 3>> triangles;

  /// Appends `other` (its vertex indices shifted).
  void append(const TriangleMesh& other);
};

/// The grid x ∈ [x0, x1], z ∈ [z0, z1] with `step` spacing, at y = −elevation(x, z).
/// Triangles face up (−Y).
TriangleMesh heightfield_mesh(const std::function<double(double, double)>& elevation, double x0,
                              double x1, double z0, double z1, double step);

/// An axis-aligned box between corners `lo` and `hi`, faces pointing outwards.
TriangleMesh box_mesh(const Vec3& lo, const Vec3& hi);

/// A rock: an icosphere of radius `radius` centred at `centre`, each vertex pushed in or out
/// by up to `roughness` × radius, flattened to `squash` of its height.
TriangleMesh rock_mesh(const Vec3& centre, double radius, double roughness, double squash,
                       core::RandomSource& rng);

/// A shrub: `leaves` small random triangles of size ~`leaf_size` filling a half-ellipsoid of
/// radius `radius` and height `height` above the ground point `base` (thin, many depth edges).
TriangleMesh shrub_mesh(const Vec3& base, double radius, double height, int leaves,
                        double leaf_size, core::RandomSource& rng);

}  // namespace ekfslam::sim
