#pragma once
// The ToF folder: frames.txt, camera.yaml, 16-bit PNGs, optional groundtruth.txt
// (docs/formats.md). TofFolderWriter (tof_folder_writer.hpp) writes it.

#include <filesystem>
#include <memory>

#include "ekfslam/io/dataset.hpp"

namespace ekfslam::io {

/// Opens a ToF folder (open_dataset() has checked that it is a folder).
std::unique_ptr<Dataset> open_tof_folder_dataset(const std::filesystem::path& root,
                                                 const DatasetOptions& options);

}  // namespace ekfslam::io
