#include "progress_line.hpp"

#include <sys/ioctl.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <utility>

namespace ekfslam::app {
namespace {

// The terminal's width: stderr's window size, else $COLUMNS, else 80.
std::size_t terminal_columns() {
  winsize size{};
  if (::ioctl(STDERR_FILENO, TIOCGWINSZ, &size) == 0 && size.ws_col > 0) {
    return size.ws_col;
  }
  if (const char* columns = std::getenv("COLUMNS")) {
    const long value = std::strtol(columns, nullptr, 10);
    if (value > 0 && value < 10000) {
      return static_cast<std::size_t>(value);
    }
  }
  return 80;
}

void write_stderr(const std::string& text) {
  std::fwrite(text.data(), 1, text.size(), stderr);
  std::fflush(stderr);
}

}  // namespace

bool progress_wanted(bool quiet) {
  return !quiet && ::isatty(STDERR_FILENO) == 1;
}

ProgressLine::ProgressLine(bool enabled, std::string label, std::string unit, std::size_t total)
    : enabled_(enabled), label_(std::move(label)), unit_(std::move(unit)), meter_(total) {}

ProgressLine::~ProgressLine() {
  clear();
}

void ProgressLine::update(std::size_t done) {
  if (!enabled_) {
    return;
  }
  const std::lock_guard<std::mutex> lock(mutex_);
  started_ = true;
  if (meter_.update(done)) {
    draw_locked();
  }
}

void ProgressLine::clear() {
  const std::lock_guard<std::mutex> lock(mutex_);
  erase_locked();
  started_ = false;
}

void ProgressLine::draw_locked() {
  if (!enabled_ || !started_) {
    return;
  }
  const std::string line = core::format_progress(meter_.state(), label_, unit_, terminal_columns());
  // Back to the start of the line and over the old one; blanks where it was longer.
  std::string text(1, '\r');
  text.append(line);
  if (drawn_columns_ > line.size()) {
    text.append(drawn_columns_ - line.size(), ' ');
  }
  write_stderr(text);
  drawn_columns_ = std::max(line.size(), drawn_columns_);
}

void ProgressLine::erase_locked() {
  if (drawn_columns_ == 0) {
    return;
  }
  std::string text(1, '\r');
  text.append(drawn_columns_, ' ').push_back('\r');
  write_stderr(text);
  drawn_columns_ = 0;
}

}  // namespace ekfslam::app
