#pragma once
// The live progress line of long commands (run, simulate, benchmark, consistency): on
// stderr, so that stdout stays parseable, redrawn in place with '\r' at most 10 times a
// second, erased when the work ends (or is abandoned by an exception: the destructor), and
// drawn only when stderr is a terminal and --quiet is not given. Safe to update from
// several threads.

#include <cstddef>
#include <cstdio>
#include <mutex>
#include <string>

#include "ekfslam/core/progress.hpp"

namespace ekfslam::app {

/// True when a progress line should be drawn: not `quiet` and stderr is a terminal.
bool progress_wanted(bool quiet);

/// The help text of every command's --quiet flag.
inline constexpr const char* kQuietHelp =
    "No progress line (it is drawn on stderr only when stderr is a terminal: frames or runs "
    "done of total, rate, time left)";

class ProgressLine {
 public:
  /// `label` starts the line; `unit` is what is counted, singular ("frame", "run"). Draws
  /// nothing unless `enabled` (progress_wanted()).
  ProgressLine(bool enabled, std::string label, std::string unit, std::size_t total);
  ~ProgressLine();
  ProgressLine(const ProgressLine&) = delete;
  ProgressLine& operator=(const ProgressLine&) = delete;

  /// `done` of total finished; redraws when the meter says a report is due.
  void update(std::size_t done);
  /// Erases the line (at the end of the work; again is harmless).
  void clear();
  /// Runs `print` (which writes whole lines to stdout or stderr) with the line out of the
  /// way, then draws it again with `done` of total finished.
  template <typename Print>
  void print_above(std::size_t done, Print&& print) {
    const std::lock_guard<std::mutex> lock(mutex_);
    erase_locked();
    print();
    std::fflush(stdout);
    if (enabled_) {
      started_ = true;
      meter_.update(done);
      draw_locked();
    }
  }

 private:
  void draw_locked();
  void erase_locked();

  bool enabled_;
  std::string label_;
  std::string unit_;
  core::ProgressMeter meter_;
  std::size_t drawn_columns_ = 0;  ///< of the line on the terminal now (0: none)
  bool started_ = false;           ///< update() was called
  std::mutex mutex_;
};

}  // namespace ekfslam::app
