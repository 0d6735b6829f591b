#include "ekfslam/viz/ply_writer.hpp"

#include <array>
#include <bit>
#include <cstdint>
#include <cstring>
#include <fstream>

#include "ekfslam/core/error.hpp"

namespace ekfslam::viz {
namespace {

/// The 4 bytes of a float in little-endian order.
void append_float_le(std::vector<char>& out, float value) {
  std::array<char, 4> bytes{};
  std::memcpy(bytes.data(), &value, 4);
  if constexpr (std::endian::native == std::endian::big) {
    std::swap(bytes[0], bytes[3]);
    std::swap(bytes[1], bytes[2]);
  }
  out.insert(out.end(), bytes.begin(), bytes.end());
}

}  // namespace

void write_ply(const std::filesystem::path& path, const std::vector<MapPoint>& points) {
  std::ofstream out(path, std::ios::binary);
  if (!out) {
    throw InputError("cannot write the map " + path.string());
  }
  out << "ply\nformat binary_little_endian 1.0\ncomment written by ekfslam\n"
      << "element vertex " << points.size() << "\n"
      << "property float x\nproperty float y\nproperty float z\n"
      << "property uchar red\nproperty uchar green\nproperty uchar blue\nend_header\n";
  std::vector<char> body;
  body.reserve(points.size() * 15);
  for (const MapPoint& p : points) {
    for (int axis = 0; axis < 3; ++axis) {
      append_float_le(body, static_cast<float>(p.p_world(axis)));
    }
    const char grey = static_cast<char>(p.intensity);
    body.insert(body.end(), {grey, grey, grey});
  }
  out.write(body.data(), static_cast<std::streamsize>(body.size()));
  if (!out) {
    throw InputError("cannot write the map " + path.string());
  }
}

}  // namespace ekfslam::viz
