#include "ekfslam/frontend/features.hpp"

#include <bit>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>

namespace ekfslam::frontend {

namespace {

const char* kind_name(DescriptorKind kind) {
  return kind == DescriptorKind::float_l2 ? "float_l2" : "binary_hamming";
}

void require_same_layout(const Descriptors& a, const Descriptors& b, const char* what) {
  if (a.kind() != b.kind() || a.dimension() != b.dimension()) {
    throw std::invalid_argument(std::string("Descriptors::") + what + ": layouts differ (" +
                                kind_name(a.kind()) + "/" + std::to_string(a.dimension()) + " vs " +
                                kind_name(b.kind()) + "/" + std::to_string(b.dimension()) + ")");
  }
}

void require_row(const Descriptors& d, std::size_t i, const char* what) {
  if (i >= d.size()) {
    throw std::out_of_range(std::string("Descriptors::") + what + ": row " + std::to_string(i) +
                            " of " + std::to_string(d.size()));
  }
}

}  // namespace

std::size_t Descriptors::size() const {
  if (dimension_ == 0) {
    return 0;
  }
  return (kind_ == DescriptorKind::float_l2 ? floats_.size() : bytes_.size()) / dimension_;
}

void Descriptors::reserve(std::size_t rows) {
  if (kind_ == DescriptorKind::float_l2) {
    floats_.reserve(rows * dimension_);
  } else {
    bytes_.reserve(rows * dimension_);
  }
}

void Descriptors::clear() {
  floats_.clear();
  bytes_.clear();
}

void Descriptors::push_back(const Descriptors& other, std::size_t i) {
  require_same_layout(*this, other, "push_back");
  require_row(other, i, "push_back");
  if (kind_ == DescriptorKind::float_l2) {
    push_back_floats(other.float_row(i));
  } else {
    push_back_bytes(other.byte_row(i));
  }
}

void Descriptors::push_back_floats(const float* row) {
  if (kind_ != DescriptorKind::float_l2) {
    throw std::invalid_argument("Descriptors::push_back_floats on a binary_hamming set");
  }
  floats_.insert(floats_.end(), row, row + dimension_);
}

void Descriptors::push_back_bytes(const std::uint8_t* row) {
  if (kind_ != DescriptorKind::binary_hamming) {
    throw std::invalid_argument("Descriptors::push_back_bytes on a float_l2 set");
  }
  bytes_.insert(bytes_.end(), row, row + dimension_);
}

void Descriptors::filter(const std::vector<bool>& keep) {
  const std::size_t rows = size();
  if (keep.size() != rows) {
    throw std::invalid_argument("Descriptors::filter: " + std::to_string(keep.size()) +
                                " flags for " + std::to_string(rows) + " rows");
  }
  // Compacts in place, rows keep their order.
  auto compact = [&](auto& buffer) {
    std::size_t out = 0;
    for (std::size_t i = 0; i < rows; ++i) {
      if (!keep[i]) {
        continue;
      }
      if (out != i) {
        std::memmove(buffer.data() + out * dimension_, buffer.data() + i * dimension_,
                     dimension_ * sizeof(buffer[0]));
      }
      ++out;
    }
    buffer.resize(out * dimension_);
  };
  if (kind_ == DescriptorKind::float_l2) {
    compact(floats_);
  } else {
    compact(bytes_);
  }
}

double Descriptors::distance(std::size_t i, const Descriptors& other, std::size_t j) const {
  require_same_layout(*this, other, "distance");
  require_row(*this, i, "distance");
  require_row(other, j, "distance");
  if (kind_ == DescriptorKind::float_l2) {
    const float* a = float_row(i);
    const float* b = other.float_row(j);
    double sum = 0.0;
    for (std::size_t k = 0; k < dimension_; ++k) {
      const double d = static_cast<double>(a[k]) - static_cast<double>(b[k]);
      sum += d * d;
    }
    return std::sqrt(sum);
  }
  const std::uint8_t* a = byte_row(i);
  const std::uint8_t* b = other.byte_row(j);
  int bits = 0;
  for (std::size_t k = 0; k < dimension_; ++k) {
    bits += std::popcount(static_cast<unsigned>(a[k] ^ b[k]));
  }
  return static_cast<double>(bits);
}

}  // namespace ekfslam::frontend
