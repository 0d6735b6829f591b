#include "ekfslam/core/progress.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <utility>
#include <vector>

namespace ekfslam::core {

double steady_seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

ProgressMeter::ProgressMeter(std::size_t total, double min_interval_s, SecondsClock clock)
    : clock_(std::move(clock)), min_interval_s_(min_interval_s), start_s_(clock_()) {
  state_.total = total;
}

bool ProgressMeter::update(std::size_t done) {
  const double now_s = clock_();
  state_.done = std::clamp(done, state_.done, state_.total);
  state_.elapsed_s = std::max(0.0, now_s - start_s_);
  if (!first_done_) {
    first_done_ = state_.done;
    first_s_ = now_s;
  }
  const std::size_t counted = state_.done - *first_done_;
  if (counted > 0 && now_s > first_s_) {
    const double rate = static_cast<double>(counted) / (now_s - first_s_);
    if (!state_.rate_per_s) {
      state_.time_per_item = rate < 1.0;
    } else if (state_.time_per_item ? rate >= 2.0 : rate < 0.5) {
      state_.time_per_item = !state_.time_per_item;
    }
    state_.rate_per_s = rate;
  }
  if (state_.done == state_.total) {
    state_.remaining_s = 0.0;
  } else if (state_.rate_per_s) {
    state_.remaining_s = static_cast<double>(state_.total - state_.done) / *state_.rate_per_s;
  }
  bool due = !last_report_s_ || now_s - *last_report_s_ >= min_interval_s_;
  if (state_.done == state_.total && !reported_total_) {
    due = true;
    reported_total_ = true;
  }
  if (due) {
    last_report_s_ = now_s;
  }
  return due;
}

std::string format_duration(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0.0 || seconds > 1e9) {
    return "--:--";
  }
  const auto s = static_cast<long long>(std::llround(seconds));
  char text[32];
  if (s >= 3600) {
    std::snprintf(text, sizeof text, "%lld:%02lld:%02lld", s / 3600, s / 60 % 60, s % 60);
  } else {
    std::snprintf(text, sizeof text, "%lld:%02lld", s / 60, s % 60);
  }
  return text;
}

std::string format_rate(double per_s, std::string_view unit, bool time_per_item) {
  if (!(per_s > 0.0)) {
    return "";
  }
  char text[64];
  const int n = static_cast<int>(unit.size());
  if (time_per_item) {
    std::snprintf(text, sizeof text, "%.1f s/%.*s", 1.0 / per_s, n, unit.data());
  } else {
    std::snprintf(text, sizeof text, "%.1f %.*ss/s", per_s, n, unit.data());
  }
  return text;
}

std::string format_progress(const ProgressState& state, std::string_view label,
                            std::string_view unit, std::size_t width) {
  constexpr std::size_t kMaxBar = 30;
  constexpr std::size_t kMinBar = 10;
  const std::size_t columns = width > 0 ? width - 1 : 0;
  const std::size_t percent = state.total > 0 ? 100 * state.done / state.total : 100;

  // The parts after the bar, separated by two spaces; the count as wide as the total's.
  char count[96];
  const int digits = static_cast<int>(std::to_string(state.total).size());
  std::snprintf(count, sizeof count, "%3zu%%  %*zu/%zu %.*ss", percent, digits, state.done,
                state.total, static_cast<int>(unit.size()), unit.data());
  std::string tail = count;
  if (state.rate_per_s) {
    tail += "  " + format_rate(*state.rate_per_s, unit, state.time_per_item);
  }
  tail += "  " + format_duration(state.remaining_s.value_or(-1.0)) + " left";
  // The bar's width is set by the widest tail of this total (a rate of 9999.9 a second or
  // 999.9 s each, 1:00:00 left), so that it does not jump as the figures change.
  const std::size_t widest_rate = std::max(format_rate(9999.9, unit, false).size(),
                                           format_rate(1.0 / 999.9, unit, true).size());
  const std::size_t widest_tail =
      std::max(tail.size(), std::strlen(count) + 2 + widest_rate + 2 + 12);  // "1:00:00 left"

  std::string head(label);
  const auto fits = [&](std::size_t bar) {
    const std::size_t bar_columns = bar > 0 ? bar + 2 + 1 : 0;  // "[...]" and a space
    const std::size_t label_columns = head.empty() ? 0 : head.size() + 1;
    return label_columns + bar_columns + (bar > 0 ? widest_tail : tail.size()) <= columns;
  };
  std::size_t bar = kMaxBar;
  while (bar > kMinBar && !fits(bar)) {
    --bar;
  }
  if (!fits(bar)) {
    bar = 0;
  }
  if (!fits(bar)) {
    head.clear();
  }

  std::string line;
  if (!head.empty()) {
    line.append(head).push_back(' ');
  }
  if (bar > 0) {
    const std::size_t filled = state.total > 0 ? bar * state.done / state.total : bar;
    line.push_back('[');
    line.append(filled, '#').append(bar - filled, '.').append("] ");
  }
  line.append(tail);
  if (line.size() > columns) {
    line.resize(columns);
  }
  return line;
}

}  // namespace ekfslam::core
