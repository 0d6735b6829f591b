#include "ekfslam/io/tof_frame_list.hpp"

#include <cmath>
#include <fstream>
#include <string_view>

#include "ekfslam/core/error.hpp"
#include "ekfslam/io/text_fields.hpp"

namespace ekfslam::io {

namespace {

double parse_scale(const std::vector<std::string_view>& fields, const std::filesystem::path& file,
                   std::size_t line_number) {
  const std::string key(fields[0]);
  if (fields.size() != 2) {
    throw InputError(file_line(file, line_number) + ": header key '" + key +
                     "' needs exactly one value, e.g. `# " + key + " 5000`");
  }
  const auto value = parse_double(fields[1]);
  if (!value || !std::isfinite(*value) || *value <= 0.0) {
    throw InputError(file_line(file, line_number) + ": " + key + " '" + std::string(fields[1]) +
                     "' is not a positive number");
  }
  return *value;
}

}  // namespace

TofFrameList parse_tof_frame_list(std::istream& in, const std::filesystem::path& file) {
  TofFrameList list;
  std::string line;
  std::size_t line_number = 0;
  while (std::getline(in, line)) {
    ++line_number;
    const std::string_view text = trim(line);
    if (text.empty()) {
      continue;
    }
    if (text.front() == '#') {
      const auto fields = split_fields(text.substr(1));
      if (!fields.empty() && fields[0] == "range_scale") {
        list.range_scale = parse_scale(fields, file, line_number);
      } else if (!fields.empty() && fields[0] == "confidence_scale") {
        list.confidence_scale = parse_scale(fields, file, line_number);
      }
      continue;
    }
    const auto fields = split_fields(text);
    if (fields.size() != 4) {
      throw InputError(file_line(file, line_number) +
                       ": expected 4 fields `timestamp intensity range confidence|-`, found " +
                       std::to_string(fields.size()));
    }
    const auto timestamp = parse_double(fields[0]);
    if (!timestamp || !std::isfinite(*timestamp)) {
      throw InputError(file_line(file, line_number) + ": timestamp '" + std::string(fields[0]) +
                       "' is not a finite number");
    }
    TofFrameEntry entry;
    entry.timestamp = *timestamp;
    entry.intensity = std::string(fields[1]);
    entry.range = std::string(fields[2]);
    entry.confidence = fields[3] == "-" ? std::string() : std::string(fields[3]);
    entry.listed_in = file_line(file.filename(), line_number);
    list.frames.push_back(std::move(entry));
  }
  return list;
}

TofFrameList read_tof_frame_list(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) {
    throw InputError("cannot open '" + file.string() + "': check that it exists and is readable");
  }
  return parse_tof_frame_list(in, file);
}

}  // namespace ekfslam::io
