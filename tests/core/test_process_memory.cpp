#include "ekfslam/core/process_memory.hpp"

#include <gtest/gtest.h>

#include <cstdlib>

namespace ekfslam::core {
namespace {

/// Writes a byte of every page of `block` through a volatile pointer, so that the compiler
/// cannot drop the writes of a block that is freed unread, and every page becomes resident.
void touch_pages(char* block, std::size_t bytes) {
  volatile char* pages = block;
  for (std::size_t i = 0; i < bytes; i += 4096) {
    pages[i] = 1;
  }
}

TEST(ProcessMemory, ParsesResidentAndPeakFromAStatusText) {
  const ProcessMemory memory = parse_proc_status(
      "Name:\tekfslam\nVmPeak:\t  900000 kB\nVmHWM:\t  123456 kB\nVmRSS:\t   65432 kB\n"
      "Threads:\t1\n");
  EXPECT_EQ(memory.rss_kib, 65432u);
  EXPECT_EQ(memory.peak_rss_kib, 123456u);
}

TEST(ProcessMemory, AbsentOrMalformedFieldsStayZero) {
  const ProcessMemory memory = parse_proc_status("Name:\tx\nVmRSS:\tmany kB\n\n");
  EXPECT_EQ(memory.rss_kib, 0u);
  EXPECT_EQ(memory.peak_rss_kib, 0u);
}

TEST(ProcessMemory, ThisProcessPeakCoversItsResidentSetAndGrowsWithTouchedMemory) {
  const ProcessMemory before = process_memory();
  EXPECT_GT(before.rss_kib, 0u);
  EXPECT_GE(before.peak_rss_kib, before.rss_kib);
  constexpr std::size_t kBytes = std::size_t{64} << 20;  // above any peak of this test
  char* block = static_cast<char*>(std::malloc(kBytes));
  ASSERT_NE(block, nullptr);
  touch_pages(block, kBytes);
  const ProcessMemory touched = process_memory();
  EXPECT_GE(touched.rss_kib, before.rss_kib + (kBytes >> 10) * 9 / 10);
  EXPECT_GE(touched.peak_rss_kib, touched.rss_kib);
  std::free(block);
}

// AddressSanitizer brings its own allocator, which mallopt does not configure.
#if defined(__SANITIZE_ADDRESS__)
#define EKFSLAM_OWN_ALLOCATOR 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define EKFSLAM_OWN_ALLOCATOR 1
#endif
#endif

#ifndef EKFSLAM_OWN_ALLOCATOR
TEST(ProcessMemory, RetainedFreedMemoryStaysInTheProcess) {
  retain_freed_memory();
  constexpr std::size_t kBytes = std::size_t{32} << 20;  // glibc would mmap and unmap it
  char* block = static_cast<char*>(std::malloc(kBytes));
  ASSERT_NE(block, nullptr);
  touch_pages(block, kBytes);
  const ProcessMemory touched = process_memory();
  std::free(block);
  const ProcessMemory freed = process_memory();
  EXPECT_GE(freed.rss_kib + (kBytes >> 10) / 10, touched.rss_kib);
}
#endif

}  // namespace
}  // namespace ekfslam::core
