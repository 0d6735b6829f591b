#include "ekfslam/io/sr4000_dat.hpp"

#include <array>
#include <cmath>
#include <fstream>
#include <string>
#include <string_view>

#include "ekfslam/core/error.hpp"
#include "ekfslam/io/text_fields.hpp"

namespace ekfslam::io {

namespace {

constexpr std::array<const char*, 5> kImageBlocks = {"Calibrated Distance", "Calibrated xVector",
                                                     "Calibrated yVector", "Amplitude",
                                                     "Confidence map"};

bool is_timestamp_block(std::string_view name) {
  return name.find("time stamp") != std::string_view::npos;
}

/// Parser state for one image block.
struct Block {
  int index = -1;          ///< into kImageBlocks, -1 for a block we skip
  bool timestamp = false;  ///< the time-stamp block
  std::size_t line = 0;    ///< line of its `%` header
  int rows = 0;            ///< rows read so far
};

class DatParser {
 public:
  DatParser(const std::filesystem::path& file, int width, int height)
      : file_(file), width_(width), height_(height) {
    for (cv::Mat* image : images()) {
      image->create(height, width, CV_32FC1);
    }
  }

  Sr4000Frame parse(std::string_view text) {
    std::size_t line_number = 0;
    while (!text.empty()) {
      const std::size_t end = text.find('\n');
      const std::string_view line = trim(text.substr(0, end));
      text.remove_prefix(end == std::string_view::npos ? text.size() : end + 1);
      ++line_number;
      if (line.empty()) {
        continue;
      }
      if (line.front() == '%') {
        start_block(trim(line.substr(1)), line_number);
      } else {
        data_line(line, line_number);
      }
    }
    finish_block();
    for (std::size_t i = 0; i < kImageBlocks.size(); ++i) {
      if (!seen_[i]) {
        throw InputError(file_.string() + ": block '% " + kImageBlocks[i] +
                         "' is missing; an SR4000 .dat frame needs the blocks Calibrated "
                         "Distance, Calibrated xVector, Calibrated yVector, Amplitude, "
                         "Confidence map");
      }
    }
    return std::move(frame_);
  }

 private:
  std::array<cv::Mat*, 5> images() {
    return {&frame_.z, &frame_.x, &frame_.y, &frame_.amplitude, &frame_.confidence};
  }

  std::string block_label() const {
    return file_.string() + ": block '% " + std::string(kImageBlocks[block_.index]) + "'";
  }

  void start_block(std::string_view name, std::size_t line_number) {
    finish_block();
    block_ = Block{};
    block_.line = line_number;
    block_.timestamp = is_timestamp_block(name);
    for (std::size_t i = 0; i < kImageBlocks.size(); ++i) {
      if (name == kImageBlocks[i]) {
        if (seen_[i]) {
          throw InputError(file_.string() + ":" + std::to_string(line_number) + ": block '% " +
                           kImageBlocks[i] + "' appears twice");
        }
        seen_[i] = true;
        block_.index = static_cast<int>(i);
      }
    }
  }

  void finish_block() {
    if (block_.index >= 0 && block_.rows != height_) {
      throw InputError(block_label() + " (line " + std::to_string(block_.line) + ") has " +
                       std::to_string(block_.rows) + " rows, expected " + std::to_string(height_));
    }
    block_ = Block{};
  }

  void data_line(std::string_view line, std::size_t line_number) {
    if (block_.timestamp) {
      block_.timestamp = false;  // only its first line's first value is the time stamp
      const auto fields = split_fields(line);
      const auto value = fields.empty() ? std::nullopt : parse_double(fields[0]);
      if (value && std::isfinite(*value)) {
        frame_.timestamp_ms = *value;
      }
      return;
    }
    if (block_.index < 0) {
      return;  // a block we do not use, or text before the first block
    }
    if (block_.rows >= height_) {
      throw InputError(block_label() + ": line " + std::to_string(line_number) + " is row " +
                       std::to_string(block_.rows + 1) + ", expected " + std::to_string(height_) +
                       " rows");
    }
    auto* row = images()[block_.index]->ptr<float>(block_.rows);
    const auto fields = split_fields(line);
    if (static_cast<int>(fields.size()) != width_) {
      throw InputError(block_label() + ": line " + std::to_string(line_number) + " (row " +
                       std::to_string(block_.rows + 1) + ") has " + std::to_string(fields.size()) +
                       " values, expected " + std::to_string(width_));
    }
    for (int c = 0; c < width_; ++c) {
      const auto value = parse_double(fields[c]);
      if (!value) {
        throw InputError(block_label() + ": line " + std::to_string(line_number) + ", column " +
                         std::to_string(c + 1) + ": '" + std::string(fields[c]) +
                         "' is not a number");
      }
      row[c] = static_cast<float>(*value);
    }
    ++block_.rows;
  }

  std::filesystem::path file_;
  int width_;
  int height_;
  Sr4000Frame frame_;
  Block block_;
  std::array<bool, 5> seen_{};
};

}  // namespace

Sr4000Frame parse_sr4000_dat(std::string_view text, const std::filesystem::path& file, int width,
                             int height) {
  return DatParser(file, width, height).parse(text);
}

Sr4000Frame read_sr4000_dat(const std::filesystem::path& file, int width, int height) {
  const std::optional<std::string> text = read_file_text(file);
  if (!text) {
    throw InputError("cannot open '" + file.string() + "': check that it exists and is readable");
  }
  return parse_sr4000_dat(*text, file, width, height);
}

std::optional<double> parse_sr4000_timestamp_ms(std::string_view tail) {
  const std::size_t marker = tail.rfind("time stamp");
  if (marker == std::string_view::npos) {
    return std::nullopt;
  }
  const std::size_t line_end = tail.find('\n', marker);
  if (line_end == std::string_view::npos) {
    return std::nullopt;
  }
  const std::string_view rest = tail.substr(line_end + 1);
  const auto fields = split_fields(rest.substr(0, rest.find('\n')));
  const auto value = fields.empty() ? std::nullopt : parse_double(fields[0]);
  if (value && std::isfinite(*value)) {
    return value;
  }
  return std::nullopt;
}

std::optional<double> read_sr4000_timestamp_ms(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary | std::ios::ate);
  if (!in) {
    throw InputError("cannot open '" + file.string() + "': check that it exists and is readable");
  }
  // The time-stamp block is the last one: one row of 176 values, a few kB at most.
  constexpr std::streamoff kTail = 16384;
  const std::streamoff size = in.tellg();
  if (size < 0) {
    throw InputError("cannot read '" + file.string() + "': check that it is a regular file");
  }
  const std::streamoff start = size > kTail ? size - kTail : 0;
  in.seekg(start);
  std::string tail(static_cast<std::size_t>(size - start), '\0');
  in.read(tail.data(), static_cast<std::streamsize>(tail.size()));
  return parse_sr4000_timestamp_ms(tail);
}

bool sr4000_pixel_valid(float x, float y, float z, float amplitude) {
  return std::isfinite(x) && std::isfinite(y) && std::isfinite(z) && z > 0.0f && amplitude > 0.0f;
}

}  // namespace ekfslam::io
