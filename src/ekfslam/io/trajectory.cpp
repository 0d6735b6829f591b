#include "ekfslam/io/trajectory.hpp"

#include <cmath>
#include <fstream>
#include <istream>
#include <string>

#include "ekfslam/core/error.hpp"
#include "ekfslam/io/text_fields.hpp"

namespace ekfslam::io {

namespace {

[[noreturn]] void fail_line(const std::string& source_name, std::size_t line_number,
                            const std::string& what) {
  throw InputError(source_name + ":" + std::to_string(line_number) + ": " + what +
                   " (a TUM trajectory line is `timestamp tx ty tz qx qy qz qw`; '#' starts a "
                   "comment)");
}

}  // namespace

Trajectory parse_tum_trajectory(std::istream& in, const std::string& source_name) {
  static constexpr const char* kNames[8] = {"timestamp", "tx", "ty", "tz", "qx", "qy", "qz", "qw"};
  Trajectory trajectory;
  for_each_data_line(in, [&](const std::vector<std::string_view>& fields, std::size_t line_number) {
    if (fields.size() != 8) {
      fail_line(source_name, line_number,
                "expected 8 fields, found " + std::to_string(fields.size()));
    }
    double values[8];
    for (std::size_t i = 0; i < 8; ++i) {
      const auto value = parse_double(fields[i]);
      if (!value || !std::isfinite(*value)) {
        fail_line(
            source_name, line_number,
            std::string(kNames[i]) + " '" + std::string(fields[i]) + "' is not a finite number");
      }
      values[i] = *value;
    }
    const Quat q(values[7], values[4], values[5], values[6]);  // [w, x, y, z]
    const double norm = q.norm();
    if (!(norm > 1e-12)) {
      fail_line(source_name, line_number, "the quaternion is zero");
    }
    StampedPose pose;
    pose.timestamp = values[0];
    pose.T_world_cam.t = Vec3(values[1], values[2], values[3]);
    // Normalize, but leave a quaternion that is unit to rounding untouched so that
    // write_tum_trajectory() followed by reading is lossless.
    pose.T_world_cam.q = std::abs(norm - 1.0) > 1e-12 ? Quat(q / norm) : q;
    trajectory.push_back(pose);
  });
  if (in.bad()) {
    throw InputError(source_name + ": read error");
  }
  return trajectory;
}

Trajectory read_tum_trajectory(const std::filesystem::path& path) {
  std::ifstream in = open_input_file(path, "trajectory file");
  return parse_tum_trajectory(in, path.string());
}

void write_tum_trajectory(const std::filesystem::path& path, const Trajectory& trajectory) {
  write_text_file(path, "trajectory file", [&](std::ostream& out) {
    out << "# timestamp tx ty tz qx qy qz qw (T_world_cam)\n";
    for (const StampedPose& pose : trajectory) {
      const Vec3& t = pose.T_world_cam.t;
      const Quat& q = pose.T_world_cam.q;  // [w, x, y, z]
      out << format_double(pose.timestamp) << ' ' << format_double(t.x()) << ' '
          << format_double(t.y()) << ' ' << format_double(t.z()) << ' ' << format_double(q[1])
          << ' ' << format_double(q[2]) << ' ' << format_double(q[3]) << ' ' << format_double(q[0])
          << '\n';
    }
  });
}

double path_length(const Trajectory& trajectory) {
  double length = 0.0;
  for (std::size_t i = 1; i < trajectory.size(); ++i) {
    length += (trajectory[i].T_world_cam.t - trajectory[i - 1].T_world_cam.t).norm();
  }
  return length;
}

}  // namespace ekfslam::io
