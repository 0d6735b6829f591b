#pragma once
// Trajectories in the TUM format: one line per pose, `timestamp tx ty tz qx qy qz qw`
// (camera-to-world, T_world_cam), `#` starts a comment line, exactly 8 fields.

#include <filesystem>
#include <iosfwd>
#include <string>
#include <vector>

#include "ekfslam/core/pose.hpp"

namespace ekfslam::io {

struct StampedPose {
  double timestamp = 0.0;  ///< seconds
  core::Pose T_world_cam;
};

using Trajectory = std::vector<StampedPose>;

/// Parses TUM lines; throws InputError naming `source_name` and the line number on a
/// malformed line (wrong field count, not a number, non-finite, zero quaternion).
/// Quaternions are normalized on reading.
Trajectory parse_tum_trajectory(std::istream& in, const std::string& source_name);

/// Reads a TUM trajectory file; throws InputError when it cannot be opened or parsed.
Trajectory read_tum_trajectory(const std::filesystem::path& path);

/// Writes a TUM trajectory (full double precision); throws InputError when the file
/// cannot be written.
void write_tum_trajectory(const std::filesystem::path& path, const Trajectory& trajectory);

/// Sum of the distances between consecutive positions [m].
double path_length(const Trajectory& trajectory);

}  // namespace ekfslam::io
