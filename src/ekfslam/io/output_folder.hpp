#pragma once
// The output folders of every command (run, benchmark, consistency, plot, the overlay's PNGs):
// created with their parents, or one clear error.

#include <filesystem>
#include <string>

namespace ekfslam::io {

/// Creates `dir` and its missing parents (nothing when it is already a folder). Throws
/// InputError "cannot create <what> '<dir>': <reason> (<hint>)" when it cannot be created or
/// is something else than a folder.
void create_output_folder(const std::filesystem::path& dir,
                          const std::string& what = "the output folder",
                          const std::string& hint = "give --out a folder you can write");

}  // namespace ekfslam::io
