// The twin rooms (sim/twin_rooms.hpp): room B looks like room A — the frame at a pose in B is
// the frame at the same pose moved back into A, up to the sensor noise — while the drive goes
// from A into B and never back; and a texture moved with its surface is the same texture.

#include "ekfslam/sim/twin_rooms.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "ekfslam/sim/albedo_texture.hpp"
#include "ekfslam/sim/simulation.hpp"
#include "ekfslam/sim/tof_camera.hpp"

namespace ekfslam::sim {
namespace {

TEST(TwinRooms, AMovedTextureIsTheSameTexture) {
  Material a{0.5, 0.6, 17};
  Material b = a;
  b.texture_origin = Vec3(0.0, 0.0, 3.0);
  for (int i = 0; i < 20; ++i) {
    const Vec3 p(0.13 * i, -0.02 * i, 0.07 * i);
    const Vec3 n(0.0, -1.0, 0.0);
    EXPECT_NEAR(albedo(b, p + b.texture_origin, n, 0.002), albedo(a, p, n, 0.002), 1e-9) << i;
  }
  // And a texture not moved is the world's (as before the field existed).
  EXPECT_NE(albedo(a, Vec3(0.3, 0.0, 3.2), Vec3(0, -1, 0), 0.002),
            albedo(a, Vec3(0.3, 0.0, 0.2), Vec3(0, -1, 0), 0.002));
}

TEST(TwinRooms, TheDriveGoesFromAIntoBAndNeverBack) {
  const TwinRooms rooms = build_twin_rooms();
  const io::Trajectory& drive = rooms.trajectory;
  ASSERT_GT(drive.size(), 100u);
  EXPECT_LT(drive.size(), 200u);
  EXPECT_EQ(rooms.room_of(drive.front().T_world_cam), 0);
  EXPECT_EQ(rooms.room_of(drive.back().T_world_cam), 1);
  for (std::size_t k = 1; k < drive.size(); ++k) {
    EXPECT_GT(drive[k].T_world_cam.t.z(), drive[k - 1].T_world_cam.t.z()) << k;  // forward only
    EXPECT_NEAR(drive[k].timestamp - drive[k - 1].timestamp, 0.1, 1e-9);
  }
}

TEST(TwinRooms, RoomBLooksLikeRoomA) {
  const TwinRooms rooms = build_twin_rooms();
  // Without sensor noise: the images differ only where the scenes do.
  TofCameraConfig noiseless;
  noiseless.amplitude_gain = 0.0;
  noiseless.read_noise = 0.0;
  noiseless.range_noise_coefficient = 0.0;
  noiseless.mixed_pixel_probability = 0.0;
  const TofCamera camera{noiseless};
  std::size_t compared = 0;
  for (const io::StampedPose& at : rooms.trajectory) {
    if (rooms.room_of(at.T_world_cam) != 1 || compared >= 3) {
      continue;
    }
    // The pose in B and its twin in A.
    core::Pose twin = at.T_world_cam;
    twin.t -= rooms.room_offset;
    core::RandomSource rng_b = frame_noise_source(5, 0), rng_a = frame_noise_source(5, 0);
    const io::Frame b = camera.render(rooms.scene, at.T_world_cam, at.timestamp, rng_b);
    const io::Frame a = camera.render(rooms.scene, twin, at.timestamp, rng_a);
    // Pixels that see the same surface (not through the doorway ahead) see the same texture.
    std::size_t same = 0, valid = 0;
    for (int v = 0; v < a.intensity.rows; ++v) {
      for (int u = 0; u < a.intensity.cols; ++u) {
        const float ra = a.range.at<float>(v, u), rb = b.range.at<float>(v, u);
        if (ra <= 0.0f || rb <= 0.0f || ra > 2.5f) {
          continue;
        }
        ++valid;
        const double ia = a.intensity.at<std::uint16_t>(v, u);
        const double ib = b.intensity.at<std::uint16_t>(v, u);
        same += std::abs(ia - ib) <= 0.01 * ia + 1.0 && std::abs(ra - rb) < 0.005f ? 1 : 0;
      }
    }
    ASSERT_GT(valid, 5000u);
    EXPECT_GT(static_cast<double>(same), 0.99 * static_cast<double>(valid)) << at.timestamp;
    ++compared;
  }
  EXPECT_EQ(compared, 3u);
}

}  // namespace
}  // namespace ekfslam::sim
