#include "ekfslam/benchmark/sequences.hpp"

#include <algorithm>
#include <system_error>

#include "ekfslam/core/error.hpp"
#include "ekfslam/eval/endpoint_error.hpp"

namespace ekfslam::benchmark {

namespace fs = std::filesystem;

namespace {

void search(const fs::path& dir, const fs::path& data_dir, const SequenceSearch& options,
            std::vector<Sequence>& found) {
  if (options.dataset.format || io::detect_dataset_format(dir)) {
    const auto dataset = io::open_dataset(dir, options.dataset);  // a broken one is an error
    // Lexically: the children are built from data_dir, and symlinked datasets keep their
    // link's name.
    const fs::path relative = dir.lexically_relative(data_dir);
    const std::string name =
        relative.empty() || relative == "." ? folder_name(dir) : relative.generic_string();
    found.push_back(describe_sequence(*dataset, name, options.loop_max_gap_ratio));
    return;
  }
  std::error_code ec;
  std::vector<fs::path> children;
  for (const fs::directory_entry& entry : fs::directory_iterator(dir, ec)) {
    if (entry.is_directory(ec)) {
      children.push_back(entry.path());
    }
  }
  std::sort(children.begin(), children.end());
  for (const fs::path& child : children) {
    search(child, data_dir, options, found);
  }
}

}  // namespace

std::string folder_name(const fs::path& dir) {
  fs::path p = fs::absolute(dir).lexically_normal();
  if (p.filename().empty()) {
    p = p.parent_path();
  }
  return p.filename().string();
}

Sequence describe_sequence(const io::Dataset& dataset, const std::string& name,
                           double loop_max_gap_ratio) {
  Sequence s;
  s.name = name;
  s.path = dataset.root();
  s.format = io::to_string(dataset.format());
  s.frames = dataset.size();
  const auto& truth = dataset.ground_truth();
  s.has_ground_truth = truth && truth->size() >= 2;
  if (s.has_ground_truth) {
    const eval::EndpointError gap = eval::compute_loop_closure_error(*truth);
    s.gt_path_length_m = gap.length_m;
    s.gt_loop_gap_m = gap.error_m;
    s.is_loop = gap.length_m > 0.0 && gap.error_m <= loop_max_gap_ratio * gap.length_m;
  }
  return s;
}

std::vector<Sequence> find_sequences(const fs::path& data_dir, const SequenceSearch& options) {
  std::error_code ec;
  if (!fs::is_directory(data_dir, ec)) {
    throw InputError("benchmark data '" + data_dir.string() +
                     "' is not a folder: give the folder that holds the sequences");
  }
  std::vector<Sequence> found;
  search(data_dir, data_dir, options, found);
  if (found.empty()) {
    std::string formats;
    for (const std::string& name : io::dataset_format_names()) {
      formats += (formats.empty() ? "" : ", ") + name;
    }
    throw InputError("no dataset found under '" + data_dir.string() + "' (looked for " + formats +
                     " in it and in every folder below it; docs/formats.md)");
  }
  return found;
}

}  // namespace ekfslam::benchmark
