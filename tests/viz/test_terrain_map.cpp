#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "ekfslam/core/error.hpp"
#include "ekfslam/viz/map_image.hpp"
#include "ekfslam/viz/ply_writer.hpp"
#include "ekfslam/viz/voxel_map.hpp"
#include "support/test_data.hpp"
#include "viz_fixtures.hpp"

namespace ekfslam::viz {
namespace {

// The file as bytes.
std::string file_bytes(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

TEST(PlyWriter, WritesTheDocumentedLayoutAndReadsItBack) {
  ::ekfslam::test::ScratchDir dir("viz_ply");
  const std::vector<MapPoint> points = {
      {Vec3(1.5, -2.25, 3.0), 0}, {Vec3(-0.125, 1e-3, 42.0), 255}, {Vec3(0.0, 0.0, -7.75), 128}};
  const auto path = dir.path() / "map.ply";
  write_ply(path, points);

  // The bytes: the header of docs/formats.md, then 15 bytes per point, little-endian.
  const std::string header =
      "ply\nformat binary_little_endian 1.0\ncomment written by ekfslam\nelement vertex 3\n"
      "property float x\nproperty float y\nproperty float z\nproperty uchar red\n"
      "property uchar green\nproperty uchar blue\nend_header\n";
  const std::string bytes = file_bytes(path);
  ASSERT_EQ(bytes.size(), header.size() + 3 * 15);
  EXPECT_EQ(bytes.substr(0, header.size()), header);
  const std::string first = bytes.substr(header.size(), 15);
  EXPECT_EQ(first.substr(0, 4), std::string("\x00\x00\xc0\x3f", 4));  // 1.5f
  EXPECT_EQ(first.substr(4, 4), std::string("\x00\x00\x10\xc0", 4));  // -2.25f
  EXPECT_EQ(first.substr(12, 3), std::string("\x00\x00\x00", 3));     // grey 0
  EXPECT_EQ(bytes.substr(header.size() + 27, 3), "\xff\xff\xff");     // grey 255

  const std::vector<MapPoint> back = read_ply(path);
  ASSERT_EQ(back.size(), points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    EXPECT_EQ(back[i].p_world, points[i].p_world.cast<float>().cast<double>()) << i;
    EXPECT_EQ(back[i].intensity, points[i].intensity);
  }

  write_ply(dir.path() / "empty.ply", {});
  EXPECT_TRUE(read_ply(dir.path() / "empty.ply").empty());
  EXPECT_THROW(write_ply("/proc/no/such/dir/map.ply", points), InputError);
  std::ofstream(dir.path() / "short.ply", std::ios::binary) << bytes.substr(0, bytes.size() - 1);
  EXPECT_THROW(read_ply(dir.path() / "short.ply"), InputError);
  std::ofstream(dir.path() / "ascii.ply") << "ply\nformat ascii 1.0\n";
  EXPECT_THROW(read_ply(dir.path() / "ascii.ply"), InputError);
}

VoxelMapConfig voxels_of(double size_m) {
  VoxelMapConfig config;
  config.voxel_size_m = size_m;
  return config;
}

TEST(VoxelMap, KeepsOnePointPerVoxelAtTheMeanOfItsPoints) {
  VoxelMap map(voxels_of(0.1));
  map.add_point(Vec3(0.01, 0.02, 0.03), 10);
  map.add_point(Vec3(0.09, 0.08, 0.07), 30);   // the same voxel [0, 0.1)³
  map.add_point(Vec3(0.11, 0.02, 0.03), 200);  // the next one along x
  map.add_point(Vec3(-0.01, 0.02, 0.03), 50);  // the previous one (floor, not truncation)
  EXPECT_EQ(map.voxel_count(), 3u);
  EXPECT_EQ(map.points_added(), 4u);
  const std::vector<MapPoint> points = map.points();
  ASSERT_EQ(points.size(), 3u);
  int shared = 0;
  for (const MapPoint& p : points) {
    if (p.p_world.x() > 0.0 && p.p_world.x() < 0.1) {
      EXPECT_TRUE(p.p_world.isApprox(Vec3(0.05, 0.05, 0.05)));
      EXPECT_EQ(p.intensity, 20);
      ++shared;
    }
  }
  EXPECT_EQ(shared, 1);
}

TEST(VoxelMap, StopsGrowingAtItsBoundAndCountsWhatItDrops) {
  VoxelMapConfig config = voxels_of(0.1);
  config.max_voxels = 2;
  VoxelMap map(config);
  for (int i = 0; i < 5; ++i) {
    map.add_point(Vec3(0.1 * i + 0.05, 0.0, 0.0), 1);
  }
  map.add_point(Vec3(0.06, 0.0, 0.0), 1);  // an existing voxel still takes points
  EXPECT_EQ(map.voxel_count(), 2u);
  EXPECT_EQ(map.points_dropped(), 3u);
  EXPECT_EQ(map.points_added(), 3u);
  EXPECT_THROW(VoxelMap(voxels_of(0.0)), ConfigError);
}

TEST(VoxelMap, AFrameOfAPlaneFillsTheVoxelsItCoversAtThePose) {
  // 40×30 pixels, f = 40: the plane z = 1.01 m spans x = ±0.49 m, y = ±0.37 m, so 5 cm
  // voxels take indices −10…9 along x and −8…7 along y: 20 × 16 of them.
  io::Frame frame = test::flat_frame(40, 30, 40.0, 90, 1.01f);
  frame.range.at<float>(0, 0) = 0.0f;  // an invalid pixel is left out (its voxel keeps others)
  VoxelMapConfig config = voxels_of(0.05);
  VoxelMap map(config);
  core::Pose T_world_cam;
  T_world_cam.t = Vec3(10.0, 0.0, 0.0);
  map.add_frame(frame, T_world_cam);
  EXPECT_EQ(map.voxel_count(), 20u * 16u);
  EXPECT_EQ(map.points_added(), 40u * 30u - 1u);
  for (const MapPoint& p : map.points()) {
    EXPECT_NEAR(p.p_world.z(), 1.01, 1e-6);
    EXPECT_GT(p.p_world.x(), 10.0 - 0.5);
    EXPECT_LT(p.p_world.x(), 10.0 + 0.5);
    EXPECT_EQ(p.intensity, 90);
  }

  // Farther than max_range, or below the confidence threshold: left out.
  config.max_range_m = 1.0;
  VoxelMap near_only(config);
  near_only.add_frame(frame, T_world_cam);
  EXPECT_EQ(near_only.voxel_count(), 0u);
  frame.confidence = cv::Mat(30, 40, CV_32FC1, cv::Scalar(1.0f));
  frame.confidence(cv::Rect(0, 0, 20, 30)).setTo(0.2f);  // the left half, below ½ · max
  VoxelMap confident(voxels_of(0.05));
  confident.add_frame(frame, T_world_cam);
  EXPECT_EQ(confident.voxel_count(), 10u * 16u);

  frame.range = cv::Mat(10, 10, CV_32FC1);
  EXPECT_THROW(map.add_frame(frame, T_world_cam), InputError);
}

TEST(VoxelMap, SensorPointsAreUsedAsTheyAre) {
  io::Frame frame = test::flat_frame(4, 3, 4.0, 60, 2.0f);
  frame.points = cv::Mat(3, 4, CV_32FC3, cv::Scalar(0.3f, -0.2f, 2.0f));
  VoxelMap map(voxels_of(0.05));
  map.add_frame(frame, core::Pose{});
  ASSERT_EQ(map.voxel_count(), 1u);
  EXPECT_TRUE(map.points()[0].p_world.isApprox(Vec3(0.3, -0.2, 2.0), 1e-6));
}

TEST(MapImage, TheTopmostPointOfAPixelShowsAndTheTrajectoryIsDrawnOverIt) {
  // Two points at the same X–Z, one above the other (world Y points down).
  const MapPoint top{Vec3(0.6, -1.0, 0.2), 50};  // away from the path
  const MapPoint below{Vec3(0.6, 1.0, 0.2), 200};
  const std::vector<LabelledPath> paths = {
      {"run", {Vec3(-1, 0, 0), Vec3(1, 0, 2)}, cv::Scalar(0, 160, 0)}};
  const cv::Mat both = render_map_top_down({top, below}, 0.05, paths, 600);
  const cv::Mat top_only = render_map_top_down({top}, 0.05, paths, 600);
  const cv::Mat below_only = render_map_top_down({below}, 0.05, paths, 600);
  ASSERT_EQ(both.type(), CV_8UC3);
  EXPECT_EQ(std::max(both.cols, both.rows), 600);
  EXPECT_EQ(cv::norm(both, top_only, cv::NORM_INF), 0.0) << "the point below is hidden";
  // Where the two differ, each shows its point's intensity: a square of the voxel's size
  // (5 cm at about 250 px/m: a few pixels on a side).
  cv::Mat differ;
  cv::compare(top_only.reshape(1), below_only.reshape(1), differ, cv::CMP_NE);
  ASSERT_GT(cv::countNonZero(differ), 3 * 9);
  for (int r = 0; r < differ.rows; ++r) {
    for (int c = 0; c < differ.cols; ++c) {
      if (differ.at<std::uint8_t>(r, c) != 0) {
        EXPECT_EQ(top_only.reshape(1).at<std::uint8_t>(r, c), 50);
        EXPECT_EQ(below_only.reshape(1).at<std::uint8_t>(r, c), 200);
      }
    }
  }
  cv::Mat path;
  cv::inRange(both, paths[0].color, paths[0].color, path);
  EXPECT_GT(cv::countNonZero(path), 100);
}

}  // namespace
}  // namespace ekfslam::viz
