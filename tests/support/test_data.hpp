#pragma once
// Where tests find the real recorded sequences (../shared/data, read in place) and
// scratch folders for the fixtures they generate.

#include <filesystem>
#include <optional>
#include <string>

namespace ekfslam::test {

/// The shared data folder (env EKFSLAM_DATA_DIR, set by ctest), or std::nullopt when absent.
std::optional<std::filesystem::path> shared_data_dir();

/// `shared_data_dir()/relative` when it exists, else std::nullopt.
std::optional<std::filesystem::path> shared_data(const std::string& relative);

/// The whole file ("" when it cannot be read).
std::string read_text_file(const std::filesystem::path& file);

/// A fresh empty folder under the system temp dir (mkdtemp), removed with everything in it
/// when the owner goes out of scope.
class ScratchDir {
 public:
  explicit ScratchDir(const std::string& name);
  ~ScratchDir();
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

}  // namespace ekfslam::test

/// Skips the current test with a message when the shared data item is absent.
#define EKFSLAM_REQUIRE_SHARED_DATA(var, relative)                                         \
  const auto var##_opt = ::ekfslam::test::shared_data(relative);                           \
  if (!var##_opt) {                                                                        \
    GTEST_SKIP() << "shared data '" << (relative) << "' not found (set EKFSLAM_DATA_DIR)"; \
  }                                                                                        \
  const std::filesystem::path var = *var##_opt
