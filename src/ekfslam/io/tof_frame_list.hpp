#pragma once
// frames.txt of a ToF folder (docs/formats.md):
//
//   # ekfslam tof-folder
//   # range_scale 5000        range PNG value / range_scale = metres (default 5000)
//   # confidence_scale 1000   confidence PNG value / confidence_scale = confidence (default 1)
//   # timestamp intensity range confidence
//   0.0 intensity/000000.png range/000000.png confidence/000000.png
//   0.1 intensity/000001.png range/000001.png -
//
// A comment line whose first word is range_scale or confidence_scale is a header key;
// other comment lines and blank lines are ignored. Paths are relative to the folder.

#include <filesystem>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

namespace ekfslam::io {

inline constexpr double kTofDefaultRangeScale = 5000.0;
inline constexpr double kTofDefaultConfidenceScale = 1.0;

struct TofFrameEntry {
  double timestamp = 0.0;  ///< seconds
  std::string intensity;   ///< path relative to the folder
  std::string range;       ///< path relative to the folder
  std::string confidence;  ///< path relative to the folder; empty for '-'
  std::string listed_in;   ///< "frames.txt:12", for messages
};

struct TofFrameList {
  std::optional<double> range_scale;
  std::optional<double> confidence_scale;
  std::vector<TofFrameEntry> frames;
};

/// Parses the text of frames.txt from `in`; `file` names it in messages and in
/// TofFrameEntry::listed_in. Throws InputError naming the file and line for a malformed line
/// or header value.
TofFrameList parse_tof_frame_list(std::istream& in, const std::filesystem::path& file);

/// parse_tof_frame_list() of a file; throws InputError naming it when it cannot be opened.
TofFrameList read_tof_frame_list(const std::filesystem::path& file);

}  // namespace ekfslam::io
