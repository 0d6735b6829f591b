#pragma once
// The pose covariances of a run (`pose_covariance.txt` beside trajectory.txt), one line per
// pose of the trajectory that has one:
//   timestamp c00 c01 c02 c03 c04 c05 c11 c12 ... c55
// the 21 entries of the upper triangle, row by row, of the 6×6 covariance of the pose error
// in minimal coordinates [δr; δθ] (core/pose_error.hpp): δr the position error in the world
// frame [m], δθ the rotation vector of q̂* ⊗ q in the estimated camera frame [rad]. '#'
// starts a comment line. docs/formats.md has the details.

#include <filesystem>
#include <iosfwd>
#include <string>
#include <vector>

#include "ekfslam/core/types.hpp"

namespace ekfslam::io {

struct StampedCovariance {
  double timestamp = 0.0;  ///< seconds, as the pose's in trajectory.txt
  Mat6 covariance = Mat6::Zero();
};

using PoseCovariances = std::vector<StampedCovariance>;

/// Parses the lines; throws InputError naming `source_name` and the line number on a
/// malformed line (not 22 fields, not a finite number, a negative variance).
PoseCovariances parse_pose_covariances(std::istream& in, const std::string& source_name);

/// Reads a pose covariance file; throws InputError when it cannot be opened or parsed.
PoseCovariances read_pose_covariances(const std::filesystem::path& path);

/// Writes the file (full double precision, the upper triangle of each covariance); throws
/// InputError when it cannot be written.
void write_pose_covariances(const std::filesystem::path& path, const PoseCovariances& covariances);

}  // namespace ekfslam::io
