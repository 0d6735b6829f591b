#pragma once
// The list files of the TUM RGB-D layout: rgb.txt / depth.txt (`timestamp path`) and
// associations.txt (`t_rgb rgb_path t_depth depth_path`), and association by timestamp.

#include <cstddef>
#include <filesystem>
#include <iosfwd>
#include <string>
#include <vector>

namespace ekfslam::io {

struct ListEntry {
  double timestamp = 0.0;  ///< seconds
  std::string path;        ///< as written in the list, relative to the dataset root
  std::string listed_in;   ///< "rgb.txt:12": the list file's name and line, for messages
};

/// One frame of a TUM dataset: the colour image and the depth image that go together.
struct ImagePair {
  ListEntry colour;
  ListEntry depth;
};

/// Parses a `timestamp path` list ('#' comments and blank lines skipped) from `in`; `file`
/// names it in messages and in ListEntry::listed_in. Throws InputError naming the file and
/// line for a malformed line.
std::vector<ListEntry> parse_tum_list(std::istream& in, const std::filesystem::path& file);

/// parse_tum_list() of a file; throws InputError naming the file when it cannot be opened.
std::vector<ListEntry> read_tum_list(const std::filesystem::path& file);

/// Pairs each colour entry with the depth entry nearest in time, within max_difference [s],
/// one to one, greedily by smallest difference (as the TUM benchmark's associate.py);
/// sorted by colour timestamp.
std::vector<ImagePair> associate_by_timestamp(const std::vector<ListEntry>& colour,
                                              const std::vector<ListEntry>& depth,
                                              double max_difference);

/// Parses associations.txt (4 fields per line) from `in`; `file` names it in messages. The
/// usual column order is colour then depth; when the first line's paths appear in the lists
/// the other way round, the columns are swapped. Throws InputError naming the file and line
/// for a malformed line.
std::vector<ImagePair> parse_associations(std::istream& in, const std::filesystem::path& file,
                                          const std::vector<ListEntry>& colour,
                                          const std::vector<ListEntry>& depth);

/// parse_associations() of a file; throws InputError naming the file when it cannot be opened.
std::vector<ImagePair> read_associations(const std::filesystem::path& file,
                                         const std::vector<ListEntry>& colour,
                                         const std::vector<ListEntry>& depth);

}  // namespace ekfslam::io
