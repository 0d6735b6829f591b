#pragma once
// Writes (and reads back) map points as a binary little-endian PLY (the format of Stanford's range
// scans, read by MeshLab, CloudCompare, Open3D):
//
//   ply
//   format binary_little_endian 1.0
//   comment written by ekfslam
//   element vertex N
//   property float x
//   property float y
//   property float z
//   property uchar red
//   property uchar green
//   property uchar blue
//   end_header
//   N × (3 float32 + 3 uint8) = 15 bytes per point
//
// The colour is the point's intensity (grey: red = green = blue).

#include <filesystem>
#include <vector>

#include "ekfslam/viz/voxel_map.hpp"

namespace ekfslam::viz {

/// Throws InputError naming the file when it cannot be written.
void write_ply(const std::filesystem::path& path, const std::vector<MapPoint>& points);

/// Reads a file of exactly this layout (comments and the order of nothing else may vary):
/// the points with their red value as intensity. Throws InputError naming the file when it
/// cannot be read, is not such a PLY, or is shorter than its header says.
std::vector<MapPoint> read_ply(const std::filesystem::path& path);

}  // namespace ekfslam::viz
