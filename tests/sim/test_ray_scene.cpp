// Ray casting: the packet query gives the single-ray query's hits.

#include "ekfslam/sim/ray_scene.hpp"

#include <gtest/gtest.h>

#include <optional>
#include <vector>

#include "ekfslam/core/error.hpp"
#include "ekfslam/core/random.hpp"

namespace ekfslam::sim {
namespace {

/// Two boxes and a rock in front of the origin, open beyond them.
RayScene small_scene() {
  RayScene scene;
  scene.add(box_mesh(Vec3(-2, -1, 3), Vec3(0.5, 1, 4)), Material{0.5, 0.6, 1});
  scene.add(box_mesh(Vec3(0.2, -0.5, 2), Vec3(1.5, 0.5, 2.5)), Material{0.3, 0.4, 2});
  core::RandomSource rng(3);
  scene.add(rock_mesh(Vec3(-0.5, 0.3, 1.5), 0.3, 0.2, 0.7, rng), Material{0.4, 0.5, 3});
  scene.commit();
  return scene;
}

TEST(RayScene, PacketQueryGivesTheSingleRayHits) {
  const RayScene scene = small_scene();
  const Vec3 origin(0.1, -0.05, 0.0);
  std::vector<Vec3> directions;
  for (int k = 0; k < 203; ++k) {  // not a multiple of the packet size
    directions.push_back(k % 17 == 5
                             ? Vec3::Zero()
                             : Vec3(0.01 * k - 1.0, 0.3 * std::sin(0.1 * k), 1.0).normalized());
  }
  std::vector<std::optional<RayHit>> hits(directions.size());
  scene.intersect(origin, directions, 3.8, hits);
  int hit_count = 0, miss_count = 0;
  for (std::size_t k = 0; k < directions.size(); ++k) {
    const std::optional<RayHit> single =
        directions[k].isZero() ? std::nullopt : scene.intersect(origin, directions[k], 3.8);
    ASSERT_EQ(hits[k].has_value(), single.has_value()) << k;
    if (!single) {
      ++miss_count;
      continue;
    }
    ++hit_count;
    EXPECT_NEAR(hits[k]->distance, single->distance, 1e-6) << k;
    EXPECT_NEAR((hits[k]->normal - single->normal).norm(), 0.0, 1e-6) << k;
    EXPECT_EQ(hits[k]->material, single->material) << k;
  }
  EXPECT_GT(hit_count, 100);
  EXPECT_GT(miss_count, 10);  // the zero directions, and past the boxes within 3.8 m
}

TEST(RayScene, PacketQueryNeedsOneHitPerDirection) {
  const RayScene scene = small_scene();
  const std::vector<Vec3> directions(4, Vec3::UnitZ());
  std::vector<std::optional<RayHit>> hits(3);
  EXPECT_THROW(scene.intersect(Vec3::Zero(), directions, 10.0, hits), Error);
}

}  // namespace
}  // namespace ekfslam::sim
