// Brute-force nearest-neighbour matching (SPEC §2.3) over blocks of the full distance
// matrix: one pass gives every previous row its two nearest current rows (for Lowe's ratio)
// and every current row its nearest previous row (for the mutual check).
//
// L2: d² = |p|² + |c|² − 2 p·c with the dot products as one Eigen matrix product per block
// (≈ 4× faster than cv::BFMatcher's knnMatch in both directions at 600×600 SIFT, measured).
// Hamming: XOR + popcount over 64-bit words, with a hardware-popcount clone of the kernel
// chosen at load time where the compiler supports it (the generic popcount is ≈ 8× slower).

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "ekfslam/core/error.hpp"
#include "ekfslam/frontend/feature_extractor.hpp"

#if defined(__GNUC__) && defined(__x86_64__) && defined(__linux__) && !defined(__POPCNT__)
#define EKFSLAM_POPCNT_CLONES __attribute__((target_clones("popcnt", "default")))
#else
#define EKFSLAM_POPCNT_CLONES
#endif

namespace ekfslam::frontend {

namespace {

using RowMatrixF = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

/// Previous rows per block: bounds the distance buffer to kBlockRows × |current| floats.
constexpr std::size_t kBlockRows = 256;
constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr std::size_t kNone = std::numeric_limits<std::size_t>::max();

struct NearestTwo {  // of one previous row, among the current rows
  float best = kInf;
  float second = kInf;
  std::size_t best_index = kNone;
};

struct Nearest {  // of one current row, among the previous rows
  float best = kInf;
  std::size_t best_index = kNone;
};

EKFSLAM_POPCNT_CLONES
void hamming_block(const std::uint8_t* previous, std::size_t rows, const std::uint8_t* current,
                   std::size_t current_rows, std::size_t dimension, float* out) {
  const std::size_t words = dimension / 8;
  for (std::size_t r = 0; r < rows; ++r) {
    const std::uint8_t* p = previous + r * dimension;
    float* out_row = out + r * current_rows;
    for (std::size_t j = 0; j < current_rows; ++j) {
      const std::uint8_t* c = current + j * dimension;
      int bits = 0;
      for (std::size_t w = 0; w < words; ++w) {
        std::uint64_t a = 0;
        std::uint64_t b = 0;
        std::memcpy(&a, p + 8 * w, 8);
        std::memcpy(&b, c + 8 * w, 8);
        bits += __builtin_popcountll(a ^ b);
      }
      for (std::size_t k = 8 * words; k < dimension; ++k) {
        bits += __builtin_popcount(static_cast<unsigned>(p[k] ^ c[k]));
      }
      out_row[j] = static_cast<float>(bits);
    }
  }
}

/// Folds one block of distances (rows × |current|, row-major; previous rows first_row…) into
/// the per-row and per-column nearest neighbours. Ties keep the lower index as the best and
/// make the pair ambiguous for the ratio test (second == best).
void fold_block(const float* block, std::size_t first_row, std::size_t rows,
                std::size_t current_rows, std::vector<NearestTwo>& of_previous,
                std::vector<Nearest>& of_current) {
  for (std::size_t r = 0; r < rows; ++r) {
    const std::size_t i = first_row + r;
    const float* row = block + r * current_rows;
    NearestTwo near = of_previous[i];
    for (std::size_t j = 0; j < current_rows; ++j) {
      const float d = row[j];
      if (d < near.best) {
        near.second = near.best;
        near.best = d;
        near.best_index = j;
      } else if (d < near.second) {
        near.second = d;
      }
      if (d < of_current[j].best) {
        of_current[j].best = d;
        of_current[j].best_index = i;
      }
    }
    of_previous[i] = near;
  }
}

/// Squared L2 distances (float_l2) or bit counts (binary_hamming), folded block by block.
void nearest_neighbours(const Descriptors& previous, const Descriptors& current,
                        std::vector<NearestTwo>& of_previous, std::vector<Nearest>& of_current) {
  const std::size_t np = previous.size();
  const std::size_t nc = current.size();
  const std::size_t dim = previous.dimension();
  of_previous.assign(np, NearestTwo{});
  of_current.assign(nc, Nearest{});
  const std::size_t block_rows = std::min(np, kBlockRows);

  if (previous.kind() == DescriptorKind::binary_hamming) {
    std::vector<float> block(block_rows * nc);
    for (std::size_t i0 = 0; i0 < np; i0 += block_rows) {
      const std::size_t rows = std::min(block_rows, np - i0);
      hamming_block(previous.byte_row(i0), rows, current.byte_row(0), nc, dim, block.data());
      fold_block(block.data(), i0, rows, nc, of_previous, of_current);
    }
    return;
  }

  const auto n_p = static_cast<Eigen::Index>(np);
  const auto n_c = static_cast<Eigen::Index>(nc);
  const auto n_d = static_cast<Eigen::Index>(dim);
  const Eigen::Map<const RowMatrixF> P(previous.float_row(0), n_p, n_d);
  const Eigen::Map<const RowMatrixF> C(current.float_row(0), n_c, n_d);
  const Eigen::VectorXf p_norm2 = P.rowwise().squaredNorm();
  const Eigen::RowVectorXf c_norm2 = C.rowwise().squaredNorm().transpose();
  RowMatrixF block(static_cast<Eigen::Index>(block_rows), n_c);
  for (std::size_t i0 = 0; i0 < np; i0 += block_rows) {
    const std::size_t rows = std::min(block_rows, np - i0);
    const auto n_r = static_cast<Eigen::Index>(rows);
    const auto r0 = static_cast<Eigen::Index>(i0);
    auto dots = block.topRows(n_r);
    dots.noalias() = P.middleRows(r0, n_r) * C.transpose();
    for (Eigen::Index r = 0; r < n_r; ++r) {
      // |p − c|² ≥ 0; rounding can make the expansion slightly negative.
      dots.row(r) = (c_norm2.array() + p_norm2(r0 + r) - 2.0f * dots.row(r).array()).max(0.0f);
    }
    fold_block(block.data(), i0, rows, nc, of_previous, of_current);
  }
}

void validate(const MatchConfig& config) {
  if (!(std::isfinite(config.ratio) && config.ratio > 0.0 && config.ratio <= 1.0)) {
    throw ConfigError("MatchConfig.ratio = " + std::to_string(config.ratio) +
                      ": must be in (0, 1]");
  }
}

}  // namespace

std::vector<Match> match_descriptors(const Descriptors& previous, const Descriptors& current,
                                     const MatchConfig& config) {
  validate(config);
  if (previous.empty() || current.empty()) {
    return {};
  }
  if (previous.kind() != current.kind() || previous.dimension() != current.dimension()) {
    throw std::invalid_argument("match_descriptors: descriptor kinds or dimensions differ (" +
                                std::to_string(previous.dimension()) + " vs " +
                                std::to_string(current.dimension()) + ")");
  }

  std::vector<NearestTwo> of_previous;
  std::vector<Nearest> of_current;
  nearest_neighbours(previous, current, of_previous, of_current);

  // Lowe's ratio on the previous → current search: best < ratio · second (squared for L2).
  // With one current row there is no second candidate (second = ∞) and the best is accepted.
  const bool squared = previous.kind() == DescriptorKind::float_l2;
  const auto ratio = static_cast<float>(squared ? config.ratio * config.ratio : config.ratio);
  auto passes_ratio = [&](const NearestTwo& n) { return n.best < ratio * n.second; };

  std::vector<Match> matches;
  if (config.mutual_check) {
    // Each current row has one nearest previous row, so walking the current rows yields
    // the output sorted by `current` with no sort.
    matches.reserve(std::min(previous.size(), current.size()));
    for (std::size_t j = 0; j < current.size(); ++j) {
      const std::size_t i = of_current[j].best_index;
      if (i == kNone || of_previous[i].best_index != j || !passes_ratio(of_previous[i])) {
        continue;
      }
      matches.push_back({i, j, previous.distance(i, current, j)});
    }
    return matches;
  }
  matches.reserve(previous.size());
  for (std::size_t i = 0; i < previous.size(); ++i) {
    const NearestTwo& n = of_previous[i];
    if (n.best_index != kNone && passes_ratio(n)) {
      matches.push_back({i, n.best_index, previous.distance(i, current, n.best_index)});
    }
  }
  std::sort(matches.begin(), matches.end(), [](const Match& a, const Match& b) {
    return a.current != b.current ? a.current < b.current : a.previous < b.previous;
  });
  return matches;
}

}  // namespace ekfslam::frontend
