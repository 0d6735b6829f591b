#pragma once
// The progress of long work (frames of a run, runs of a benchmark): how much is done, at
// what rate, how long is left, and when it is worth telling — at most every
// `min_interval_s`, never once per item when items are fast. Pure logic on an injected
// clock; drawing it (the command line's terminal line, the Python callback) is the
// caller's, and nothing here changes the work itself.

#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <string_view>

namespace ekfslam::core {

/// Seconds on a monotonic clock (any origin).
using SecondsClock = std::function<double()>;

/// std::chrono::steady_clock in seconds.
double steady_seconds();

/// Where the work stood at the last ProgressMeter::update.
struct ProgressState {
  std::size_t done = 0;
  std::size_t total = 0;
  double elapsed_s = 0.0;  ///< from the meter's start to the last update
  /// Items per second since the first update (its count and time: work before it, such as
  /// a setup or a first item that started the meter late, does not count); none until
  /// more is done than at the first update.
  std::optional<double> rate_per_s;
  std::optional<double> remaining_s;  ///< (total − done) / rate; 0 when all is done
  /// Show the rate as seconds per item: chosen below 1 a second at the first rate, then
  /// kept until the rate leaves [0.5, 2] a second, so that it does not flip at 1.
  bool time_per_item = false;
};

class ProgressMeter {
 public:
  /// Starts the clock. `min_interval_s` is the shortest time between two reports (0.1: at
  /// most 10 a second).
  explicit ProgressMeter(std::size_t total, double min_interval_s = 0.1,
                         SecondsClock clock = steady_seconds);

  /// Records that `done` items are finished (clamped to total; a smaller count than before
  /// is ignored). Returns true when a report is due: the first update, the first that
  /// reaches total, and otherwise one at least min_interval_s after the last report.
  bool update(std::size_t done);

  ProgressState state() const { return state_; }
  std::size_t total() const { return state_.total; }

 private:
  SecondsClock clock_;
  double min_interval_s_;
  double start_s_;
  std::optional<std::size_t> first_done_;  ///< the count at the first update
  double first_s_ = 0.0;                   ///< and its time: the rate counts from there
  std::optional<double> last_report_s_;
  bool reported_total_ = false;
  ProgressState state_;
};

/// "0:07", "12:34", "1:02:03" (rounded to the second; "--:--" for a negative or non-finite
/// time).
std::string format_duration(double seconds);

/// The rate of `unit`s ("frame", "run"): "45.2 frames/s", or with `time_per_item` the time
/// each takes, "12.5 s/run"; "" for a rate that is not positive.
std::string format_rate(double per_s, std::string_view unit, bool time_per_item);

/// The progress line, at most width − 1 columns (a terminal wraps a line that fills the
/// last one):
///   "LABEL [#######.......]  45%  123/549 frames  45.2 frames/s  0:09 left"
/// The bar takes what the widest text of this total leaves (at most 30 columns, so that it
/// keeps its width while the figures change); on a narrow terminal it goes first, then the
/// label, then the line is cut. `unit` is singular ("frame": "frames").
std::string format_progress(const ProgressState& state, std::string_view label,
                            std::string_view unit, std::size_t width);

}  // namespace ekfslam::core
