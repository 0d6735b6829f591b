#include "ekfslam/io/tum_lists.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <string_view>
#include <tuple>
#include <unordered_set>

#include "ekfslam/core/error.hpp"
#include "ekfslam/io/text_fields.hpp"

namespace ekfslam::io {

namespace {

double parse_timestamp(std::string_view field, const std::filesystem::path& file,
                       std::size_t line_number) {
  const auto value = parse_double(field);
  if (!value || !std::isfinite(*value)) {
    throw InputError(file_line(file, line_number) + ": timestamp '" + std::string(field) +
                     "' is not a finite number");
  }
  return *value;
}

}  // namespace

std::vector<ListEntry> parse_tum_list(std::istream& in, const std::filesystem::path& file) {
  std::vector<ListEntry> entries;
  for_each_data_line(in, [&](const std::vector<std::string_view>& fields, std::size_t line) {
    if (fields.size() != 2) {
      throw InputError(file_line(file, line) + ": expected 2 fields `timestamp path`, found " +
                       std::to_string(fields.size()));
    }
    entries.push_back(ListEntry{parse_timestamp(fields[0], file, line), std::string(fields[1]),
                                file_line(file.filename(), line)});
  });
  return entries;
}

std::vector<ListEntry> read_tum_list(const std::filesystem::path& file) {
  std::ifstream in = open_input_file(file, "list file");
  return parse_tum_list(in, file);
}

std::vector<ImagePair> associate_by_timestamp(const std::vector<ListEntry>& colour,
                                              const std::vector<ListEntry>& depth,
                                              double max_difference) {
  std::vector<std::size_t> depth_order(depth.size());
  for (std::size_t i = 0; i < depth.size(); ++i) {
    depth_order[i] = i;
  }
  std::sort(depth_order.begin(), depth_order.end(),
            [&](std::size_t a, std::size_t b) { return depth[a].timestamp < depth[b].timestamp; });
  // Candidate pairs within the window, then greedy one-to-one by smallest difference.
  std::vector<std::tuple<double, std::size_t, std::size_t>> candidates;
  for (std::size_t c = 0; c < colour.size(); ++c) {
    const double t = colour[c].timestamp;
    auto it =
        std::lower_bound(depth_order.begin(), depth_order.end(), t - max_difference,
                         [&](std::size_t d, double value) { return depth[d].timestamp < value; });
    for (; it != depth_order.end() && depth[*it].timestamp <= t + max_difference; ++it) {
      candidates.emplace_back(std::abs(depth[*it].timestamp - t), c, *it);
    }
  }
  std::sort(candidates.begin(), candidates.end());
  std::vector<bool> colour_used(colour.size(), false);
  std::vector<bool> depth_used(depth.size(), false);
  std::vector<ImagePair> pairs;
  for (const auto& [difference, c, d] : candidates) {
    if (!colour_used[c] && !depth_used[d]) {
      colour_used[c] = depth_used[d] = true;
      pairs.push_back(ImagePair{colour[c], depth[d]});
    }
  }
  std::stable_sort(pairs.begin(), pairs.end(), [](const ImagePair& a, const ImagePair& b) {
    return a.colour.timestamp < b.colour.timestamp;
  });
  return pairs;
}

std::vector<ImagePair> parse_associations(std::istream& in, const std::filesystem::path& file,
                                          const std::vector<ListEntry>& colour,
                                          const std::vector<ListEntry>& depth) {
  std::unordered_set<std::string> colour_paths;
  std::unordered_set<std::string> depth_paths;
  for (const ListEntry& entry : colour) {
    colour_paths.insert(entry.path);
  }
  for (const ListEntry& entry : depth) {
    depth_paths.insert(entry.path);
  }
  std::vector<ImagePair> pairs;
  bool swapped = false;
  for_each_data_line(in, [&](const std::vector<std::string_view>& fields, std::size_t line) {
    if (fields.size() != 4) {
      throw InputError(file_line(file, line) +
                       ": expected 4 fields `t_rgb rgb_path t_depth depth_path`, found " +
                       std::to_string(fields.size()));
    }
    const std::string listed_in = file_line(file.filename(), line);
    ListEntry first{parse_timestamp(fields[0], file, line), std::string(fields[1]), listed_in};
    ListEntry second{parse_timestamp(fields[2], file, line), std::string(fields[3]), listed_in};
    if (pairs.empty()) {
      swapped = depth_paths.count(first.path) > 0 && colour_paths.count(second.path) > 0;
    }
    pairs.push_back(swapped ? ImagePair{second, first} : ImagePair{first, second});
  });
  return pairs;
}

std::vector<ImagePair> read_associations(const std::filesystem::path& file,
                                         const std::vector<ListEntry>& colour,
                                         const std::vector<ListEntry>& depth) {
  std::ifstream in = open_input_file(file, "list file");
  return parse_associations(in, file, colour, depth);
}

}  // namespace ekfslam::io
