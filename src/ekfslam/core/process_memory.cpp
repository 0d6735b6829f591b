#include "ekfslam/core/process_memory.hpp"

#include <malloc.h>

#include <fstream>
#include <sstream>

namespace ekfslam::core {

ProcessMemory parse_proc_status(const std::string& status) {
  ProcessMemory memory;
  std::istringstream lines(status);
  std::string line;
  while (std::getline(lines, line)) {
    std::istringstream fields(line);
    std::string key;
    std::size_t kib = 0;
    if (!(fields >> key >> kib)) {
      continue;
    }
    if (key == "VmRSS:") {
      memory.rss_kib = kib;
    } else if (key == "VmHWM:") {
      memory.peak_rss_kib = kib;
    }
  }
  return memory;
}

ProcessMemory process_memory() {
  std::ifstream file("/proc/self/status");
  std::ostringstream text;
  text << file.rdbuf();
  return parse_proc_status(text.str());
}

void retain_freed_memory() {
  ::mallopt(M_MMAP_THRESHOLD, 64 << 20);
  ::mallopt(M_TRIM_THRESHOLD, 256 << 20);
}

}  // namespace ekfslam::core
