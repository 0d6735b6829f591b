#include "support/test_data.hpp"

#include <stdlib.h>  // mkdtemp

#include <cstdlib>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <system_error>

namespace ekfslam::test {

std::string read_text_file(const std::filesystem::path& file) {
  std::ifstream in(file);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::optional<std::filesystem::path> shared_data_dir() {
  const char* env = std::getenv("EKFSLAM_DATA_DIR");
  std::filesystem::path dir = env ? env : EKFSLAM_DEFAULT_DATA_DIR;
  std::error_code ec;
  if (std::filesystem::is_directory(dir, ec)) {
    return dir;
  }
  return std::nullopt;
}

std::optional<std::filesystem::path> shared_data(const std::string& relative) {
  const auto dir = shared_data_dir();
  if (!dir) {
    return std::nullopt;
  }
  std::error_code ec;
  const auto p = *dir / relative;
  if (std::filesystem::exists(p, ec)) {
    return p;
  }
  return std::nullopt;
}

ScratchDir::ScratchDir(const std::string& name) {
  std::string pattern =
      (std::filesystem::temp_directory_path() / ("ekfslam_test_" + name + "_XXXXXX")).string();
  if (::mkdtemp(pattern.data()) == nullptr) {
    throw std::runtime_error("ScratchDir: cannot create a folder from " + pattern);
  }
  path_ = pattern;
}

ScratchDir::~ScratchDir() {
  std::error_code ec;
  std::filesystem::remove_all(path_, ec);
}

}  // namespace ekfslam::test
