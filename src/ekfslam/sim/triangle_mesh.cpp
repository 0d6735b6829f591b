#include "ekfslam/sim/triangle_mesh.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <utility>

namespace ekfslam::sim {

void TriangleMesh::append(const TriangleMesh& other) {
  const auto offset = static_cast<std::uint32_t>(vertices.size());
  vertices.insert(vertices.end(), other.vertices.begin(), other.vertices.end());
  for (const auto& t : other.triangles) {
    triangles.push_back({t[0] + offset, t[1] + offset, t[2] + offset});
  }
}

TriangleMesh heightfield_mesh(const std::function<double(double, double)>& elevation, double x0,
                              double x1, double z0, double z1, double step) {
  TriangleMesh mesh;
  const int nx = std::max(1, static_cast<int>(std::ceil((x1 - x0) / step)));
  const int nz = std::max(1, static_cast<int>(std::ceil((z1 - z0) / step)));
  mesh.vertices.reserve(static_cast<std::size_t>((nx + 1) * (nz + 1)));
  for (int j = 0; j <= nz; ++j) {
    for (int i = 0; i <= nx; ++i) {
      const double x = x0 + (x1 - x0) * i / nx;
      const double z = z0 + (z1 - z0) * j / nz;
      mesh.vertices.emplace_back(x, -elevation(x, z), z);
    }
  }
  const auto index = [nx](int i, int j) { return static_cast<std::uint32_t>(j * (nx + 1) + i); };
  for (int j = 0; j < nz; ++j) {
    for (int i = 0; i < nx; ++i) {
      // Winding so that the geometric normal (e1 × e2) points up (−Y).
      mesh.triangles.push_back({index(i, j), index(i, j + 1), index(i + 1, j)});
      mesh.triangles.push_back({index(i + 1, j), index(i, j + 1), index(i + 1, j + 1)});
    }
  }
  return mesh;
}

TriangleMesh box_mesh(const Vec3& lo, const Vec3& hi) {
  TriangleMesh mesh;
  for (int k = 0; k < 8; ++k) {
    mesh.vertices.emplace_back((k & 1) ? hi.x() : lo.x(), (k & 2) ? hi.y() : lo.y(),
                               (k & 4) ? hi.z() : lo.z());
  }
  // Each face as a quad (a, b, c, d) counter-clockwise seen from outside.
  constexpr std::array<std::array<std::uint32_t, 4>, 6> faces = {{
      {0, 2, 6, 4},  // -x
      {1, 5, 7, 3},  // +x
      {0, 4, 5, 1},  // -y
      {2, 3, 7, 6},  // +y
      {0, 1, 3, 2},  // -z
      {4, 6, 7, 5},  // +z
  }};
  for (const auto& f : faces) {
    mesh.triangles.push_back({f[0], f[1], f[2]});
    mesh.triangles.push_back({f[0], f[2], f[3]});
  }
  return mesh;
}

namespace {

/// A unit icosphere subdivided `levels` times.
TriangleMesh unit_icosphere(int levels) {
  const double p = (1.0 + std::sqrt(5.0)) / 2.0;
  TriangleMesh mesh;
  for (const Vec3& v : {Vec3(-1, p, 0), Vec3(1, p, 0), Vec3(-1, -p, 0), Vec3(1, -p, 0),
                        Vec3(0, -1, p), Vec3(0, 1, p), Vec3(0, -1, -p), Vec3(0, 1, -p),
                        Vec3(p, 0, -1), Vec3(p, 0, 1), Vec3(-p, 0, -1), Vec3(-p, 0, 1)}) {
    mesh.vertices.push_back(v.normalized());
  }
  mesh.triangles = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                    {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                    {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                    {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  for (int level = 0; level < levels; ++level) {
    std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> midpoints;
    const auto midpoint = [&](std::uint32_t a, std::uint32_t b) {
      const auto key = std::minmax(a, b);
      const auto it = midpoints.find(key);
      if (it != midpoints.end()) {
        return it->second;
      }
      mesh.vertices.push_back((mesh.vertices[a] + mesh.vertices[b]).normalized());
      const auto index = static_cast<std::uint32_t>(mesh.vertices.size() - 1);
      midpoints.emplace(key, index);
      return index;
    };
    std::vector<std::array<std::uint32_t, 3>> finer;
    for (const auto& t : mesh.triangles) {
      const std::uint32_t ab = midpoint(t[0], t[1]), bc = midpoint(t[1], t[2]),
                          ca = midpoint(t[2], t[0]);
      finer.push_back({t[0], ab, ca});
      finer.push_back({t[1], bc, ab});
      finer.push_back({t[2], ca, bc});
      finer.push_back({ab, bc, ca});
    }
    mesh.triangles = std::move(finer);
  }
  return mesh;
}

}  // namespace

TriangleMesh rock_mesh(const Vec3& centre, double radius, double roughness, double squash,
                       core::RandomSource& rng) {
  TriangleMesh mesh = unit_icosphere(2);
  for (Vec3& v : mesh.vertices) {
    const double r = radius * (1.0 + roughness * rng.uniform(-1.0, 1.0));
    v = centre + Vec3(v.x() * r, v.y() * r * squash, v.z() * r);
  }
  return mesh;
}

TriangleMesh shrub_mesh(const Vec3& base, double radius, double height, int leaves,
                        double leaf_size, core::RandomSource& rng) {
  TriangleMesh mesh;
  for (int i = 0; i < leaves; ++i) {
    // A point in the half-ellipsoid above the base (y down: above means y < base.y).
    Vec3 u;
    do {
      u = Vec3(rng.uniform(-1.0, 1.0), rng.uniform(0.0, 1.0), rng.uniform(-1.0, 1.0));
    } while (u.squaredNorm() > 1.0);
    const Vec3 centre = base + Vec3(radius * u.x(), -height * u.y(), radius * u.z());
    const auto first = static_cast<std::uint32_t>(mesh.vertices.size());
    for (int k = 0; k < 3; ++k) {
      mesh.vertices.push_back(centre + leaf_size * rng.normal_vec3(0.6));
    }
    mesh.triangles.push_back({first, first + 1, first + 2});
  }
  return mesh;
}

}  // namespace ekfslam::sim
