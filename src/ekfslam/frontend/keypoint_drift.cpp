#include "ekfslam/frontend/keypoint_drift.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>
#include <tuple>
#include <utility>

#include "ekfslam/core/chi_square.hpp"
#include "ekfslam/core/error.hpp"
#include "ekfslam/frontend/anisotropic_fit.hpp"

namespace ekfslam::frontend {

void validate(const KeypointDriftConfig& c) {
  require_config(c.window >= 1, "ekf.landmark_drift_window", ">= 1", static_cast<double>(c.window));
  require_config(c.min_residuals >= 1 && c.min_residuals <= c.window,
                 "ekf.landmark_drift_min_residuals", "in [1, ekf.landmark_drift_window]",
                 static_cast<double>(c.min_residuals));
  require_config(c.min_tracks >= 4, "ekf.landmark_drift_min_tracks", ">= 4",
                 static_cast<double>(c.min_tracks));
  require_config(c.max_sigma_px > 0.0, "ekf.landmark_drift_max_px", "> 0", c.max_sigma_px);
}

namespace {

constexpr std::size_t kNone = std::numeric_limits<std::size_t>::max();
constexpr double kInfinity = std::numeric_limits<double>::infinity();
// σ_d² is a difference of two variances of about 2σ_w² each, known to a few per cent over
// the window: its lower confidence bound, v₂ − v₁ − 2 SE, is taken, so that white noise alone
// (σ_w = 1 px: SE ≈ 0.07 px² over 2000 tracks) does not read as a drift of ~0.25 px. The SE
// treats v₁ and v₂ as independent (they are positively correlated: conservative), each from
// n residuals with var(v̂) ≈ 1.5 v² / n (the robust estimate's, above the mean's v² / n).
constexpr double kVarianceOfEstimate = 1.5;
constexpr double kLowerBoundSigmas = 2.0;

/// to − π(T_to_from p_from), or +∞ when the point does not project into `to`'s camera.
Vec2 residual(const Keypoint& from, const Keypoint& to, const core::Pose& T_to_from,
              const camera::PinholeCamera& camera) {
  const std::optional<Vec2> predicted = camera.project(T_to_from.transform(from.p_cam));
  return predicted ? Vec2(to.pixel - *predicted) : Vec2::Constant(kInfinity);
}

double residual_sq(const Keypoint& from, const Keypoint& to, const core::Pose& T_to_from,
                   const camera::PinholeCamera& camera) {
  return residual(from, to, T_to_from, camera).squaredNorm();
}

/// Each index of `pixels` with its nearest one: nearest pairs first, each index in one pair.
std::vector<std::pair<std::size_t, std::size_t>> neighbour_pairs(const std::vector<Vec2>& pixels) {
  std::vector<std::tuple<double, std::size_t, std::size_t>> all;
  for (std::size_t i = 0; i < pixels.size(); ++i) {
    for (std::size_t j = i + 1; j < pixels.size(); ++j) {
      all.emplace_back((pixels[i] - pixels[j]).squaredNorm(), i, j);
    }
  }
  std::sort(all.begin(), all.end());
  std::vector<bool> used(pixels.size(), false);
  std::vector<std::pair<std::size_t, std::size_t>> pairs;
  for (const auto& [d2, i, j] : all) {
    if (!used[i] && !used[j]) {
      used[i] = used[j] = true;
      pairs.emplace_back(i, j);
    }
  }
  return pairs;
}

/// T_from_to refitted on the pairs (from[i], to[i]) from `T_init`.
std::optional<core::Pose> refit(const std::vector<const Keypoint*>& from,
                                const std::vector<const Keypoint*>& to, const core::Pose& T_init) {
  std::vector<Vec3> src, dst;
  std::vector<Mat3> src_cov, dst_cov;
  for (std::size_t i = 0; i < from.size(); ++i) {
    dst.push_back(from[i]->p_cam);
    dst_cov.push_back(from[i]->p_cam_covariance);
    src.push_back(to[i]->p_cam);
    src_cov.push_back(to[i]->p_cam_covariance);
  }
  return refine_rigid_transform(src, dst, src_cov, dst_cov, T_init);
}

double median_of(std::vector<double> values) {
  const auto middle = values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2);
  std::nth_element(values.begin(), middle, values.end());
  return *middle;
}

bool same_keypoints(std::span<const Keypoint> x, std::span<const Keypoint> y) {
  return std::equal(x.begin(), x.end(), y.begin(), y.end(),
                    [](const Keypoint& p, const Keypoint& q) { return p.pixel == q.pixel; });
}

}  // namespace

TrackResiduals three_frame_residuals(std::span<const Keypoint> a, std::span<const Keypoint> b,
                                     std::span<const Keypoint> c, std::span<const Track> tracks,
                                     const core::Pose& T_ab, const core::Pose& T_bc,
                                     const camera::PinholeCamera& camera, std::size_t min_tracks,
                                     bool remove_shared) {
  for (const Track& t : tracks) {
    if (t.a >= a.size() || t.b >= b.size() || t.c >= c.size()) {
      throw std::invalid_argument("three_frame_residuals: track index out of range");
    }
  }
  TrackResiduals out;
  if (tracks.size() < min_tracks) {
    return out;
  }
  // The gate: both links' residuals under VRO's motions below χ²₂(0.9999) / χ²₂(0.5) times
  // the step's median lag-1 residual.
  const core::Pose T_ba = core::inverse(T_ab);
  const core::Pose T_cb = core::inverse(T_bc);
  std::vector<double> link_ab, link_bc;
  for (const Track& t : tracks) {
    link_ab.push_back(residual_sq(a[t.a], b[t.b], T_ba, camera));
    link_bc.push_back(residual_sq(b[t.b], c[t.c], T_cb, camera));
  }
  std::vector<double> links = link_ab;
  links.insert(links.end(), link_bc.begin(), link_bc.end());
  const double gate = median_of(std::move(links)) * core::chi_square_quantile(0.9999, 2.0) /
                      core::chi_square_quantile(0.5, 2.0);
  std::vector<const Keypoint*> pa, pb, pc;
  for (std::size_t i = 0; i < tracks.size(); ++i) {
    if (std::isfinite(link_ab[i]) && std::isfinite(link_bc[i]) && link_ab[i] <= gate &&
        link_bc[i] <= gate) {
      pa.push_back(&a[tracks[i].a]);
      pb.push_back(&b[tracks[i].b]);
      pc.push_back(&c[tracks[i].c]);
    }
  }
  const std::size_t n = pa.size();
  if (n < min_tracks) {
    return out;
  }
  const std::optional<core::Pose> ab = refit(pa, pb, T_ab);
  const std::optional<core::Pose> bc = refit(pb, pc, T_bc);
  const std::optional<core::Pose> ac = refit(pa, pc, core::compose(T_ab, T_bc));
  if (!ab || !bc || !ac) {
    return out;
  }
  // A fit of 6 parameters to 2n pixel coordinates absorbs 6 of their 2n degrees of freedom.
  const double scale = 2.0 * static_cast<double>(n) / (2.0 * static_cast<double>(n) - 6.0);
  const core::Pose T_ba_fit = core::inverse(*ab);
  const core::Pose T_cb_fit = core::inverse(*bc);
  const core::Pose T_ca_fit = core::inverse(*ac);
  std::vector<Vec2> ab_residuals, bc_residuals, ac_residuals, pixels;
  for (std::size_t i = 0; i < n; ++i) {
    ab_residuals.push_back(residual(*pa[i], *pb[i], T_ba_fit, camera));
    bc_residuals.push_back(residual(*pb[i], *pc[i], T_cb_fit, camera));
    ac_residuals.push_back(residual(*pa[i], *pc[i], T_ca_fit, camera));
    pixels.push_back(pc[i]->pixel);
  }
  const auto add = [&](const Vec2& ab, const Vec2& bc, const Vec2& ac) {
    out.lag1.push_back(scale * ab.squaredNorm());
    out.lag1.push_back(scale * bc.squaredNorm());
    out.lag2.push_back(scale * ac.squaredNorm());
  };
  if (!remove_shared) {
    for (std::size_t i = 0; i < n; ++i) {
      add(ab_residuals[i], bc_residuals[i], ac_residuals[i]);
    }
    return out;
  }
  for (const auto& [i, j] : neighbour_pairs(pixels)) {
    add(ab_residuals[i] - ab_residuals[j], bc_residuals[i] - bc_residuals[j],
        ac_residuals[i] - ac_residuals[j]);
  }
  return out;
}

KeypointDriftEstimator::KeypointDriftEstimator(const KeypointDriftConfig& config,
                                               double initial_sigma_px)
    : config_(validated(config)),
      sigma_px_(initial_sigma_px),
      lag1_(2 * config_.window, 2.0),
      lag2_(config_.window, 2.0) {
  require_config(initial_sigma_px >= 0.0, "ekf.landmark_drift_px", ">= 0", initial_sigma_px);
}

void KeypointDriftEstimator::add(const FrameFeatures& previous, const FrameFeatures& current,
                                 std::span<const Match> matches, const core::Pose& T_prev_cur,
                                 const camera::PinholeCamera& camera) {
  if (!config_.enabled) {
    return;
  }
  for (const Match& m : matches) {
    if (m.current >= current.keypoints.size() || m.previous >= previous.keypoints.size()) {
      throw std::invalid_argument("KeypointDriftEstimator::add: match index out of range");
    }
  }
  if (has_pair_ && same_keypoints(b_, previous.keypoints)) {
    std::vector<Track> tracks;
    for (const Match& m : matches) {
      if (match_in_a_[m.previous] != kNone) {
        tracks.push_back({match_in_a_[m.previous], m.previous, m.current});
      }
    }
    const TrackResiduals r =
        three_frame_residuals(a_, b_, current.keypoints, tracks, T_ab_, T_prev_cur, camera,
                              config_.min_tracks, config_.remove_shared);
    lag1_.add(r.lag1);
    lag2_.add(r.lag2);
    if (!r.lag2.empty() && lag2_.size() >= config_.min_residuals) {
      const double v1 = lag1_.variance();
      const double v2 = lag2_.variance();
      const double n = static_cast<double>(lag2_.size());
      const double standard_error =
          std::sqrt(kVarianceOfEstimate * (v1 * v1 / (2.0 * n) + v2 * v2 / n));
      // A difference of two tracks holds each one's drift: twice the variance.
      const double per_track = config_.remove_shared ? 0.5 : 1.0;
      const double drift_sq = per_track * (v2 - v1 - kLowerBoundSigmas * standard_error);
      sigma_px_ = std::min(std::sqrt(std::max(drift_sq, 0.0)), config_.max_sigma_px);
    }
  }
  a_ = previous.keypoints;
  b_ = current.keypoints;
  match_in_a_.assign(b_.size(), kNone);
  for (const Match& m : matches) {
    match_in_a_[m.current] = m.previous;
  }
  T_ab_ = T_prev_cur;
  has_pair_ = true;
}

}  // namespace ekfslam::frontend
