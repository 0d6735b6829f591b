#include "ekfslam/io/pose_covariance_file.hpp"

#include <cmath>
#include <fstream>
#include <istream>

#include "ekfslam/core/error.hpp"
#include "ekfslam/io/text_fields.hpp"

namespace ekfslam::io {
namespace {

constexpr std::size_t kFields = 22;  // the timestamp and the 21 entries of the upper triangle

[[noreturn]] void fail_line(const std::string& source_name, std::size_t line_number,
                            const std::string& what) {
  throw InputError(source_name + ":" + std::to_string(line_number) + ": " + what +
                   " (a pose covariance line is `timestamp` and the 21 upper-triangle entries "
                   "of the 6×6 covariance, row by row; '#' starts a comment)");
}

}  // namespace

PoseCovariances parse_pose_covariances(std::istream& in, const std::string& source_name) {
  PoseCovariances covariances;
  for_each_data_line(in, [&](const std::vector<std::string_view>& fields, std::size_t line_number) {
    if (fields.size() != kFields) {
      fail_line(source_name, line_number,
                "expected " + std::to_string(kFields) + " fields, found " +
                    std::to_string(fields.size()));
    }
    double values[kFields];
    for (std::size_t i = 0; i < kFields; ++i) {
      const auto value = parse_double(fields[i]);
      if (!value || !std::isfinite(*value)) {
        fail_line(source_name, line_number,
                  "field " + std::to_string(i + 1) + " '" + std::string(fields[i]) +
                      "' is not a finite number");
      }
      values[i] = *value;
    }
    StampedCovariance entry;
    entry.timestamp = values[0];
    std::size_t next = 1;
    for (Eigen::Index r = 0; r < 6; ++r) {
      for (Eigen::Index c = r; c < 6; ++c) {
        entry.covariance(r, c) = entry.covariance(c, r) = values[next++];
      }
      if (entry.covariance(r, r) < 0.0) {
        fail_line(source_name, line_number,
                  "the variance c" + std::to_string(r) + std::to_string(r) + " is negative");
      }
    }
    covariances.push_back(entry);
  });
  if (in.bad()) {
    throw InputError(source_name + ": read error");
  }
  return covariances;
}

PoseCovariances read_pose_covariances(const std::filesystem::path& path) {
  std::ifstream in = open_input_file(path, "pose covariance file");
  return parse_pose_covariances(in, path.string());
}

void write_pose_covariances(const std::filesystem::path& path, const PoseCovariances& covariances) {
  write_text_file(path, "pose covariance file", [&](std::ostream& out) {
    out << "# timestamp, then the upper triangle (row by row) of the 6x6 covariance of "
           "[dr (world, m); dtheta (camera, rad)]\n";
    for (const StampedCovariance& entry : covariances) {
      out << format_double(entry.timestamp);
      for (Eigen::Index r = 0; r < 6; ++r) {
        for (Eigen::Index c = r; c < 6; ++c) {
          out << ' ' << format_double(entry.covariance(r, c));
        }
      }
      out << '\n';
    }
  });
}

}  // namespace ekfslam::io
