#pragma once
// The sequences of a benchmark: every dataset folder under a data folder, in any format
// io::open_dataset() detects, with what its ground truth says about it.

#include <cstddef>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include "ekfslam/io/dataset.hpp"

namespace ekfslam::benchmark {

struct Sequence {
  std::string name;  ///< its folder relative to the data folder ("7scenes_1000", "a/b")
  std::filesystem::path path;
  std::string format;  ///< io::to_string(DatasetFormat)
  std::size_t frames = 0;
  bool has_ground_truth = false;
  // With ground truth only (NaN otherwise):
  double gt_path_length_m = std::numeric_limits<double>::quiet_NaN();
  double gt_loop_gap_m = std::numeric_limits<double>::quiet_NaN();  ///< |last − first|
  /// The ground truth returns to its start: gap ≤ loop_max_gap_ratio · path length. EPEN
  /// (SPEC §9) is reported for loops only.
  bool is_loop = false;
};

struct SequenceSearch {
  io::DatasetOptions dataset;
  /// 7-Scenes' 1000 frames end 0.29 m from their start over 7.42 m (3.9 %): a near loop.
  double loop_max_gap_ratio = 0.05;
};

/// Every dataset under `data_dir` (itself included), in name order: a folder whose files
/// io::detect_dataset_format() recognizes is opened (a broken one throws its InputError)
/// and not searched further; other folders are searched. Throws InputError when `data_dir`
/// is not a folder or holds no dataset. With dataset.format forced, `data_dir` itself is
/// the one sequence.
std::vector<Sequence> find_sequences(const std::filesystem::path& data_dir,
                                     const SequenceSearch& search = {});

/// The name of a folder: "7scenes_1000" for "../data/7scenes_1000/" too.
std::string folder_name(const std::filesystem::path& dir);

/// The facts of one opened dataset, named `name`.
Sequence describe_sequence(const io::Dataset& dataset, const std::string& name,
                           double loop_max_gap_ratio);

}  // namespace ekfslam::benchmark
