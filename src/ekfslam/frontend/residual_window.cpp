#include "ekfslam/frontend/residual_window.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "ekfslam/core/chi_square.hpp"

namespace ekfslam::frontend {

ResidualWindow::ResidualWindow(std::size_t capacity, double dof)
    : capacity_(capacity),
      median_(core::chi_square_quantile(0.5, dof)),
      gate_(core::chi_square_quantile(0.99, dof)),
      truncated_mean_(dof * (0.99 - 2.0 * core::chi_square_density(gate_, dof + 2.0)) / 0.99) {
  if (capacity == 0) {
    throw std::invalid_argument("ResidualWindow: capacity must be >= 1");
  }
  window_.reserve(capacity);
}

void ResidualWindow::add(std::span<const double> residuals_sq) {
  for (const double r : residuals_sq) {
    if (!std::isfinite(r)) {
      continue;
    }
    if (window_.size() < capacity_) {
      window_.push_back(r);
    } else {
      window_[next_] = r;
      next_ = (next_ + 1) % capacity_;
    }
  }
}

std::optional<double> ResidualWindow::add_and_estimate(std::span<const double> residuals_sq,
                                                       std::size_t min_residuals) {
  add(residuals_sq);
  if (window_.size() < min_residuals) {
    return std::nullopt;
  }
  return variance();
}

double ResidualWindow::variance() {
  if (window_.empty()) {
    return 0.0;
  }
  scratch_ = window_;
  const auto middle = scratch_.begin() + static_cast<std::ptrdiff_t>(scratch_.size() / 2);
  std::nth_element(scratch_.begin(), middle, scratch_.end());
  double v = *middle / median_;
  for (int iteration = 0; iteration < 30 && v > 0.0; ++iteration) {
    double sum = 0.0;
    std::size_t n = 0;
    for (const double r : window_) {
      if (r < gate_ * v) {
        sum += r;
        ++n;
      }
    }
    const double next = n > 0 ? sum / static_cast<double>(n) / truncated_mean_ : v;
    const bool settled = std::abs(next - v) <= 1e-6 * v;
    v = next;
    if (settled) {
      break;
    }
  }
  return v;
}

}  // namespace ekfslam::frontend
