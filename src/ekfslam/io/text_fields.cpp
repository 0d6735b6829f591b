#include "ekfslam/io/text_fields.hpp"

#include <array>
#include <charconv>
#include <fstream>
#include <sstream>
#include <system_error>

#include "ekfslam/core/error.hpp"

namespace ekfslam::io {

std::ifstream open_input_file(const std::filesystem::path& path, const std::string& what) {
  std::ifstream in(path);
  if (!in) {
    throw InputError("cannot open " + what + " '" + path.string() +
                     "': check that it exists and is readable");
  }
  return in;
}

void write_text_file(const std::filesystem::path& path, const std::string& what,
                     const std::function<void(std::ostream&)>& write) {
  std::ofstream out(path);
  if (!out) {
    throw InputError("cannot write " + what + " '" + path.string() +
                     "': check that its folder exists and is writable");
  }
  write(out);
  out.flush();
  if (!out) {
    throw InputError("error while writing " + what + " '" + path.string() +
                     "': check the free disk space");
  }
}

namespace {

bool is_space(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\n';
}

}  // namespace

std::vector<std::string_view> split_fields(std::string_view line) {
  std::vector<std::string_view> fields;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && is_space(line[i])) {
      ++i;
    }
    const std::size_t begin = i;
    while (i < line.size() && !is_space(line[i])) {
      ++i;
    }
    if (i > begin) {
      fields.push_back(line.substr(begin, i - begin));
    }
  }
  return fields;
}

std::string_view trim(std::string_view text) {
  while (!text.empty() && is_space(text.front())) {
    text.remove_prefix(1);
  }
  while (!text.empty() && is_space(text.back())) {
    text.remove_suffix(1);
  }
  return text;
}

std::optional<double> parse_double(std::string_view field) {
  // std::from_chars does not accept a leading '+'; TUM files never have one, but be lenient.
  if (field.size() > 1 && field.front() == '+') {
    field.remove_prefix(1);
  }
  double value = 0.0;
  const char* end = field.data() + field.size();
  const auto [ptr, ec] = std::from_chars(field.data(), end, value);
  if (field.empty() || ec != std::errc() || ptr != end) {
    return std::nullopt;
  }
  return value;
}

std::string format_double(double value) {
  std::array<char, 64> buffer{};
  const auto [ptr, ec] = std::to_chars(buffer.data(), buffer.data() + buffer.size(), value);
  return ec == std::errc() ? std::string(buffer.data(), ptr) : std::string("nan");
}

std::optional<std::string> read_file_text(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    return std::nullopt;
  }
  std::ostringstream text;
  text << in.rdbuf();  // sets text's failbit for an empty file, which is no error
  return text.str();
}

std::string file_line(const std::filesystem::path& file, std::size_t line_number) {
  return file.string() + ":" + std::to_string(line_number);
}

}  // namespace ekfslam::io
