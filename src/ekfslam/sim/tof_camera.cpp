#include "ekfslam/sim/tof_camera.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <opencv2/imgproc.hpp>
#include <optional>
#include <span>

#include "ekfslam/core/error.hpp"
#include "ekfslam/sim/wall_scene.hpp"

namespace ekfslam::sim {

camera::CameraIntrinsics TofCameraConfig::default_intrinsics() {
  camera::CameraIntrinsics K = sr4000_nominal_intrinsics();
  K.k1 = -0.12;  // mild barrel distortion, so estimators must undistort
  K.k2 = 0.02;
  return K;
}

void validate(const TofCameraConfig& c) {
  camera::validate(c.intrinsics);
  const auto positive = [](double v, const char* field) {
    require_config(std::isfinite(v) && v > 0.0, field, "> 0", v);
  };
  const auto non_negative = [](double v, const char* field) {
    require_config(std::isfinite(v) && v >= 0.0, field, ">= 0", v);
  };
  positive(c.max_range_m, "sim.camera.max_range_m");
  positive(c.amplitude_at_1m, "sim.camera.amplitude_at_1m");
  non_negative(c.background, "sim.camera.background");
  non_negative(c.amplitude_gain, "sim.camera.amplitude_gain");
  non_negative(c.read_noise, "sim.camera.read_noise");
  non_negative(c.range_noise_coefficient, "sim.camera.range_noise_coefficient");
  non_negative(c.min_amplitude, "sim.camera.min_amplitude");
  non_negative(c.blur_sigma_px, "sim.camera.blur_sigma_px");
  positive(c.mixed_pixel_jump_m, "sim.camera.mixed_pixel_jump_m");
  require_config(c.mixed_pixel_probability >= 0.0 && c.mixed_pixel_probability <= 1.0,
                 "sim.camera.mixed_pixel_probability", "in [0, 1]", c.mixed_pixel_probability);
  positive(c.sigma_full_confidence_m, "sim.camera.sigma_full_confidence_m");
}

TofCameraConfig with_sensor_noise_scaled(TofCameraConfig config, double scale) {
  require_config(std::isfinite(scale) && scale > 0.0, "sensor noise scale", "> 0", scale);
  config.amplitude_gain *= scale * scale;
  config.read_noise *= scale;
  config.range_noise_coefficient *= scale;
  return config;
}

TofCamera::TofCamera(const TofCameraConfig& config)
    : config_(config), camera_((validate(config), config.intrinsics)) {
  const int w = camera_.width(), h = camera_.height();
  rays_cam_.assign(static_cast<std::size_t>(w * h), Vec3::Zero());
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      if (const auto ray = camera_.back_project(Vec2(u, v), 1.0, camera::RangeType::radial)) {
        rays_cam_[static_cast<std::size_t>(v * w + u)] = *ray;
      }
    }
  }
  pixel_angle_ = 1.0 / std::sqrt(config.intrinsics.fx * config.intrinsics.fy);
}

namespace {

/// Mixed pixels: where the range jumps by more than `jump`, the far pixel of the pair often
/// integrates both surfaces and reports a range in between (the SR4000's "flying pixels").
void add_mixed_pixels(cv::Mat& range, double jump, double probability, core::RandomSource& rng) {
  const cv::Mat clean = range.clone();
  for (int v = 0; v < range.rows; ++v) {
    for (int u = 0; u < range.cols; ++u) {
      const float r = clean.at<float>(v, u);
      float nearest = r;
      constexpr int du[] = {1, -1, 0, 0}, dv[] = {0, 0, 1, -1};
      for (int k = 0; k < 4; ++k) {
        const int uu = u + du[k], vv = v + dv[k];
        if (uu < 0 || vv < 0 || uu >= range.cols || vv >= range.rows) {
          continue;
        }
        const float q = clean.at<float>(vv, uu);
        if (q > 0.0f && q < nearest) {
          nearest = q;
        }
      }
      if (r > 0.0f && r - nearest > jump && rng.uniform() < probability) {
        const double w = rng.uniform(0.2, 0.8);
        range.at<float>(v, u) = static_cast<float>(w * r + (1.0 - w) * nearest);
      }
    }
  }
}

/// std::lround for x in [0, 65535], inline (std::lround is a library call): halves away from
/// zero. x − ⌊x⌋ is exact.
std::uint16_t round_to_uint16(double x) {
  const auto whole = static_cast<std::uint16_t>(x);
  return static_cast<std::uint16_t>(whole + (x - whole >= 0.5 ? 1 : 0));
}

}  // namespace

io::Frame TofCamera::render(const RayScene& scene, const core::Pose& T_world_cam, double timestamp,
                            core::RandomSource& rng) const {
  const int w = camera_.width(), h = camera_.height();
  const TofCameraConfig& c = config_;
  cv::Mat amplitude(h, w, CV_32FC1, cv::Scalar(0));
  cv::Mat range(h, w, CV_32FC1, cv::Scalar(0));
  const Mat3 R = T_world_cam.rotation();
  std::vector<Vec3> directions(static_cast<std::size_t>(w));
  std::vector<std::optional<RayHit>> hits(directions.size());
  std::vector<double> cos_incidences(directions.size()), octave_sums(directions.size());
  AlbedoSampler texture;
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      const Vec3& ray = rays_cam_[static_cast<std::size_t>(v * w + u)];
      directions[static_cast<std::size_t>(u)] = ray.isZero() ? Vec3::Zero() : Vec3(R * ray);
    }
    scene.intersect(T_world_cam.t, directions, c.max_range_m, hits);
    auto* a_row = amplitude.ptr<float>(v);
    auto* r_row = range.ptr<float>(v);
    for (int u = 0; u < w; ++u) {
      const std::optional<RayHit>& hit = hits[static_cast<std::size_t>(u)];
      if (!hit) {
        continue;  // no ray, open sky or beyond the non-ambiguity range: no return
      }
      const Vec3& dir = directions[static_cast<std::size_t>(u)];
      const double cos_incidence = std::max(-hit->normal.dot(dir), 0.0);
      const double footprint = hit->distance * pixel_angle_ / std::max(cos_incidence, 0.2);
      cos_incidences[static_cast<std::size_t>(u)] = cos_incidence;
      octave_sums[static_cast<std::size_t>(u)] =
          texture.octave_sum(*hit->material, hit->point, hit->normal, footprint);
    }
    // The albedo's second step in a loop of its own: its exp and divisions overlap between
    // pixels instead of stalling each pixel's texture.
    for (int u = 0; u < w; ++u) {
      const std::optional<RayHit>& hit = hits[static_cast<std::size_t>(u)];
      if (!hit) {
        continue;
      }
      const double rho = AlbedoSampler::albedo_of_octave_sum(
          *hit->material, octave_sums[static_cast<std::size_t>(u)]);
      a_row[u] =
          static_cast<float>(c.amplitude_at_1m * rho * cos_incidences[static_cast<std::size_t>(u)] /
                             (hit->distance * hit->distance));
      r_row[u] = static_cast<float>(hit->distance);
    }
  }
  if (c.blur_sigma_px > 0.0) {
    cv::GaussianBlur(amplitude, amplitude, cv::Size(0, 0), c.blur_sigma_px);
  }
  add_mixed_pixels(range, c.mixed_pixel_jump_m, c.mixed_pixel_probability, rng);

  io::Frame frame(camera_);
  frame.timestamp = timestamp;
  frame.range_type = camera::RangeType::radial;
  frame.intensity = cv::Mat(h, w, CV_16UC1, cv::Scalar(0));
  frame.confidence = cv::Mat(h, w, CV_32FC1, cv::Scalar(0));
  // A row's standard-normal draws in one batch, in the order the pixels take them: one for
  // every pixel's amplitude, then one for its range if it keeps one.
  std::vector<double> normals(2 * static_cast<std::size_t>(w));
  for (int v = 0; v < h; ++v) {
    const auto* a_row = amplitude.ptr<float>(v);
    auto* r_row = range.ptr<float>(v);
    auto* i_row = frame.intensity.ptr<std::uint16_t>(v);
    auto* c_row = frame.confidence.ptr<float>(v);
    const auto drops_out = [&](int u) {  // too little light came back
      return r_row[u] <= 0.0f || static_cast<double>(a_row[u]) < c.min_amplitude;
    };
    std::size_t draws = 0;
    for (int u = 0; u < w; ++u) {
      draws += drops_out(u) ? 1 : 2;
    }
    rng.ziggurat_normals(std::span(normals).first(draws));
    const double* z = normals.data();
    for (int u = 0; u < w; ++u) {
      const double a = a_row[u];
      const double sigma_a =
          std::sqrt(c.amplitude_gain * (a + c.background) + c.read_noise * c.read_noise);
      const double measured = a + sigma_a * *z++;
      i_row[u] = round_to_uint16(std::clamp(measured, 0.0, 65535.0));
      if (drops_out(u)) {
        r_row[u] = 0.0f;
        continue;
      }
      const double sigma_r = c.range_noise_coefficient * std::sqrt(a + c.background) / a;
      r_row[u] = static_cast<float>(std::max(r_row[u] + sigma_r * *z++, 1e-3));
      c_row[u] = static_cast<float>(std::min(1.0, c.sigma_full_confidence_m / sigma_r));
    }
  }
  frame.range = range;
  return frame;
}

}  // namespace ekfslam::sim
