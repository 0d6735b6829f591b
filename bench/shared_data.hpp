#pragma once
// Where the benchmarks find the recorded sequences: $EKFSLAM_DATA_DIR, else the folder CMake
// was configured with (EKFSLAM_DEFAULT_DATA_DIR, ../shared/data by default).

#include <cstdlib>
#include <filesystem>

namespace ekfslam::bench {

inline std::filesystem::path shared_data() {
  const char* env = std::getenv("EKFSLAM_DATA_DIR");
  return env ? env : EKFSLAM_DEFAULT_DATA_DIR;
}

}  // namespace ekfslam::bench
