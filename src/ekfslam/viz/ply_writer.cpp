#include "ekfslam/viz/ply_writer.hpp"

#include <array>
#include <bit>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <string>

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

float read_float_le(const unsigned char* bytes) {
  std::array<unsigned char, 4> ordered{bytes[0], bytes[1], bytes[2], bytes[3]};
  if constexpr (std::endian::native == std::endian::big) {
    std::swap(ordered[0], ordered[3]);
    std::swap(ordered[1], ordered[2]);
  }
  float value = 0.0f;
  std::memcpy(&value, ordered.data(), 4);
  return value;
}

const std::vector<std::string> kHeaderAfterCount = {
    "property float x",     "property float y",    "property float z", "property uchar red",
    "property uchar green", "property uchar blue", "end_header"};

}  // namespace

void write_ply(const std::filesystem::path& path, const std::vector<MapPoint>& points) {
  std::ofstream out(path, std::ios::binary);
  if (!out) {
    throw InputError("cannot write the map " + path.string());
  }
  out << "ply\nformat binary_little_endian 1.0\ncomment written by ekfslam\n"
      << "element vertex " << points.size() << "\n";
  for (const std::string& line : kHeaderAfterCount) {
    out << line << "\n";
  }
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

std::vector<MapPoint> read_ply(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw InputError("cannot read the map " + path.string());
  }
  const auto not_ours = [&](const std::string& why) {
    return InputError(path.string() + ": not a PLY of ekfslam's map layout (" + why + ")");
  };
  std::string line;
  std::getline(in, line);
  if (line != "ply") {
    throw not_ours("no 'ply' line");
  }
  std::getline(in, line);
  if (line != "format binary_little_endian 1.0") {
    throw not_ours("format is '" + line + "'");
  }
  while (std::getline(in, line) && line.rfind("comment", 0) == 0) {
  }
  std::size_t count = 0;
  if (std::sscanf(line.c_str(), "element vertex %zu", &count) != 1) {
    throw not_ours("expected 'element vertex N', got '" + line + "'");
  }
  for (const std::string& expected : kHeaderAfterCount) {
    if (!std::getline(in, line) || line != expected) {
      throw not_ours("expected '" + expected + "', got '" + line + "'");
    }
  }
  std::vector<unsigned char> body(count * 15);
  in.read(reinterpret_cast<char*>(body.data()), static_cast<std::streamsize>(body.size()));
  if (static_cast<std::size_t>(in.gcount()) != body.size()) {
    throw InputError(path.string() + ": the header says " + std::to_string(count) +
                     " points but the file ends before them");
  }
  std::vector<MapPoint> points(count);
  for (std::size_t i = 0; i < count; ++i) {
    const unsigned char* record = body.data() + 15 * i;
    points[i].p_world =
        Vec3(read_float_le(record), read_float_le(record + 4), read_float_le(record + 8));
    points[i].intensity = record[12];
  }
  return points;
}

}  // namespace ekfslam::viz
