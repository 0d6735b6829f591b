#pragma once
// The process's memory: how much it holds (resident set) and its peak, read from
// /proc/self/status, and the malloc policy the programs that run estimators set.

#include <cstddef>
#include <string>

namespace ekfslam::core {

struct ProcessMemory {
  std::size_t rss_kib = 0;       ///< VmRSS: resident now
  std::size_t peak_rss_kib = 0;  ///< VmHWM: the largest resident set so far
};

/// VmRSS and VmHWM of a /proc/<pid>/status text; a field that is absent stays 0.
ProcessMemory parse_proc_status(const std::string& status);

/// This process's memory (/proc/self/status); zeros where the file cannot be read.
ProcessMemory process_memory();

/// SIFT allocates and frees large buffers at every frame; glibc's default returns them to
/// the OS each time, and the page faults that follow tripled SIFT's time at 640×480. This
/// keeps freed memory in the process instead (bounded by the largest frame's working set).
/// Called first thing in main() by the ekfslam app and the benchmarks.
void retain_freed_memory();

}  // namespace ekfslam::core
