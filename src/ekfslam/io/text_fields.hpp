#pragma once
// Small helpers shared by the text-format readers and writers of io/: splitting a line
// into whitespace-separated fields, locale-independent number parsing, shortest
// round-trip number formatting and reading a whole file.

#include <cstddef>
#include <filesystem>
#include <fstream>
#include <functional>
#include <istream>
#include <optional>
#include <ostream>
#include <string>
#include <string_view>
#include <vector>

namespace ekfslam::io {

/// The whitespace-separated (space, tab, CR) fields of a line.
std::vector<std::string_view> split_fields(std::string_view line);

/// The line without leading and trailing whitespace (space, tab, CR, LF).
std::string_view trim(std::string_view text);

/// Parses the whole field as a double ("nan" and "inf" included); std::nullopt otherwise.
std::optional<double> parse_double(std::string_view field);

/// The shortest decimal text that reads back as exactly `value` (std::to_chars).
std::string format_double(double value);

/// The whole content of a file (binary), or std::nullopt when it cannot be opened.
std::optional<std::string> read_file_text(const std::filesystem::path& path);

/// `path` opened for reading. Throws InputError "cannot open <what> '<path>': check that it
/// exists and is readable" when it cannot be.
std::ifstream open_input_file(const std::filesystem::path& path, const std::string& what);

/// Creates (or truncates) `path` and writes it with write(out), then flushes. Throws
/// InputError naming <what> and the path when the file cannot be created or writing fails.
void write_text_file(const std::filesystem::path& path, const std::string& what,
                     const std::function<void(std::ostream&)>& write);

/// "file:line", for error messages.
std::string file_line(const std::filesystem::path& file, std::size_t line_number);

/// Calls `on_line(fields, line_number)` for every line of `in` that is neither blank nor a
/// '#' comment (line numbers count from 1, comments included).
template <typename OnLine>
void for_each_data_line(std::istream& in, OnLine on_line) {
  std::string line;
  std::size_t line_number = 0;
  while (std::getline(in, line)) {
    ++line_number;
    const std::string_view text = trim(line);
    if (text.empty() || text.front() == '#') {
      continue;
    }
    on_line(split_fields(text), line_number);
  }
}

}  // namespace ekfslam::io
