#include "ekfslam/io/output_folder.hpp"

#include <system_error>

#include "ekfslam/core/error.hpp"

namespace ekfslam::io {

void create_output_folder(const std::filesystem::path& dir, const std::string& what,
                          const std::string& hint) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir)) {
    throw InputError("cannot create " + what + " '" + dir.string() + "': " +
                     (ec ? ec.message() : "it exists and is not a folder") + " (" + hint + ")");
  }
}

}  // namespace ekfslam::io
