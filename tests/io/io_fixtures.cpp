#include "io_fixtures.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

namespace ekfslam::test {

namespace fs = std::filesystem;

void write_text(const fs::path& path, const std::string& text) {
  fs::create_directories(path.parent_path());
  std::ofstream out(path, std::ios::binary);
  out << text;
  if (!out) {
    throw std::runtime_error("cannot write " + path.string());
  }
}

std::string read_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

int tum_fixture_raw_depth(int index, int u, int v) {
  if (v == 0 && u == 0) {
    return 0;
  }
  if (v == 0 && u == 1) {
    return 65535;
  }
  return 5000 + 1000 * index + 100 * v + u;
}

void write_tum_fixture(const fs::path& dir, int frames, int width, int height,
                       std::optional<double> yaml_depth_scale) {
  fs::create_directories(dir / "rgb");
  fs::create_directories(dir / "depth");
  std::string rgb_list = "# color images\n# timestamp filename\n";
  std::string depth_list = "# depth maps\n# timestamp filename\n";
  std::string truth = "# timestamp tx ty tz qx qy qz qw\n";
  for (int i = 0; i < frames; ++i) {
    cv::Mat colour(height, width, CV_8UC3, cv::Scalar(10 * i, 100, 200));
    cv::Mat depth(height, width, CV_16UC1);
    for (int v = 0; v < height; ++v) {
      for (int u = 0; u < width; ++u) {
        depth.at<std::uint16_t>(v, u) = static_cast<std::uint16_t>(tum_fixture_raw_depth(i, u, v));
      }
    }
    const std::string name = std::to_string(i) + ".png";
    cv::imwrite((dir / "rgb" / name).string(), colour);
    cv::imwrite((dir / "depth" / name).string(), depth);
    char line[128];
    std::snprintf(line, sizeof(line), "%.6f rgb/%s\n", 0.1 * i, name.c_str());
    rgb_list += line;
    std::snprintf(line, sizeof(line), "%.6f depth/%s\n", 0.1 * i + 0.005, name.c_str());
    depth_list += line;
    std::snprintf(line, sizeof(line), "%.6f %d 0 0 0 0 0 1\n", 0.1 * i, i);
    truth += line;
  }
  write_text(dir / "rgb.txt", rgb_list);
  write_text(dir / "depth.txt", depth_list);
  write_text(dir / "groundtruth.txt", truth);
  std::string yaml = "width: " + std::to_string(width) + "\nheight: " + std::to_string(height) +
                     "\nfx: 20\nfy: 20\ncx: " + std::to_string((width - 1) / 2.0) +
                     "\ncy: " + std::to_string((height - 1) / 2.0) + "\n";
  if (yaml_depth_scale) {
    yaml += "depth_scale: " + std::to_string(*yaml_depth_scale) + "\n";
  }
  write_text(dir / "camera.yaml", yaml);
}

camera::CameraIntrinsics sr4000_fixture_intrinsics() {
  camera::CameraIntrinsics k;
  k.width = 176;
  k.height = 144;
  k.fx = 222.0;
  k.fy = 226.0;
  k.cx = 87.0;
  k.cy = 71.0;
  k.k1 = -0.3;
  k.k2 = 0.1;
  k.p1 = 0.001;
  k.p2 = -0.002;
  return k;
}

double sr4000_fixture_z(int u, int v) {
  return 1.5 + 0.01 * u + 0.005 * v;
}

std::string sr4000_dat_text(std::optional<double> timestamp_ms, int width, int height) {
  const camera::PinholeCamera camera(sr4000_fixture_intrinsics());
  cv::Mat x(height, width, CV_64F), y(height, width, CV_64F), z(height, width, CV_64F);
  for (int v = 0; v < height; ++v) {
    for (int u = 0; u < width; ++u) {
      const auto n = camera.pixel_to_normalized(Vec2(u, v));
      const double depth = sr4000_fixture_z(u, v);
      x.at<double>(v, u) = -n->x() * depth;
      y.at<double>(v, u) = -n->y() * depth;
      z.at<double>(v, u) = depth;
    }
  }
  std::string text;
  text.reserve(800000);
  char value[32];
  const auto block = [&](const char* name, auto value_at) {
    text += std::string("% ") + name + "\n";
    for (int v = 0; v < height; ++v) {
      for (int u = 0; u < width; ++u) {
        text += value_at(u, v);
        text += u + 1 < width ? '\t' : '\n';
      }
    }
  };
  const auto invalid = [](int u, int v) { return v == 3 && (u == 5 || u == 6); };
  const auto number = [&](double number, const char* format) {
    std::snprintf(value, sizeof(value), format, number);
    return std::string(value);
  };
  block("Calibrated Distance", [&](int u, int v) -> std::string {
    if (invalid(u, v)) {
      return u == 5 ? "0.0000" : "nan";
    }
    return number(z.at<double>(v, u), "%.4f");
  });
  block("Calibrated xVector", [&](int u, int v) { return number(x.at<double>(v, u), "%.4f"); });
  block("Calibrated yVector", [&](int u, int v) { return number(y.at<double>(v, u), "%.4f"); });
  block("Amplitude", [&](int u, int v) -> std::string {
    return invalid(u, v) && u == 5 ? "0" : std::to_string(100 + u + 10 * v);
  });
  block("Confidence map", [&](int u, int v) { return std::to_string((u + v) % 8); });
  if (timestamp_ms) {
    text += "% additional data / time stamp [ms]\n" + number(*timestamp_ms, "%.0f");
    for (int u = 1; u < width; ++u) {
      text += "\tnan";
    }
    text += "\n";
  }
  return text;
}

}  // namespace ekfslam::test
