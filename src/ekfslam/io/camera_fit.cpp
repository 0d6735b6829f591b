#include "ekfslam/io/camera_fit.hpp"

#include <Eigen/Dense>
#include <cmath>
#include <cstdio>
#include <vector>

#include "ekfslam/core/error.hpp"

namespace ekfslam::io {

namespace {

/// k3 is kept only when it lowers the rms residual by more than this fraction.
constexpr double kK3MinGain = 0.05;

using Vec9 = Eigen::Matrix<double, 9, 1>;
using Mat9 = Eigen::Matrix<double, 9, 9>;

struct Sample {
  double xn, yn;  ///< normalized X/Z, Y/Z
  double u, v;    ///< pixel
};

std::vector<Sample> collect_samples(const cv::Mat& points, double min_z) {
  std::vector<Sample> samples;
  samples.reserve(points.total());
  for (int r = 0; r < points.rows; ++r) {
    const auto* row = points.ptr<cv::Vec3f>(r);
    for (int c = 0; c < points.cols; ++c) {
      const cv::Vec3f& p = row[c];
      if (std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]) && p[2] > min_z) {
        samples.push_back(
            Sample{p[0] / p[2], p[1] / p[2], static_cast<double>(c), static_cast<double>(r)});
      }
    }
  }
  return samples;
}

/// Solves pixel = f·n + c by least squares; false when degenerate.
bool fit_line(const std::vector<Sample>& samples, bool vertical, double& f, double& c) {
  double sn = 0, snn = 0, sp = 0, snp = 0;
  for (const Sample& s : samples) {
    const double n = vertical ? s.yn : s.xn;
    const double p = vertical ? s.v : s.u;
    sn += n;
    snn += n * n;
    sp += p;
    snp += n * p;
  }
  const double count = static_cast<double>(samples.size());
  const double det = count * snn - sn * sn;
  if (!(std::abs(det) > 1e-12 * count * count)) {
    return false;
  }
  f = (count * snp - sn * sp) / det;
  c = (sp - f * sn) / count;
  return std::isfinite(f) && std::isfinite(c) && f > 0.0;
}

Vec9 to_params(const camera::CameraIntrinsics& k) {
  Vec9 theta;
  theta << k.fx, k.fy, k.cx, k.cy, k.k1, k.k2, k.p1, k.p2, k.k3;
  return theta;
}

camera::CameraIntrinsics from_params(const Vec9& theta, int width, int height) {
  camera::CameraIntrinsics k;
  k.width = width;
  k.height = height;
  k.fx = theta[0];
  k.fy = theta[1];
  k.cx = theta[2];
  k.cy = theta[3];
  k.k1 = theta[4];
  k.k2 = theta[5];
  k.p1 = theta[6];
  k.p2 = theta[7];
  k.k3 = theta[8];
  return k;
}

/// The model of pinhole_camera.hpp: pixel residual of one sample and, when J is given,
/// its derivative with respect to theta (2×9).
Vec2 residual(const Vec9& theta, const Sample& s, Eigen::Matrix<double, 2, 9>* J) {
  const double x = s.xn, y = s.yn;
  const double r2 = x * x + y * y, r4 = r2 * r2, r6 = r4 * r2;
  const double radial = 1.0 + theta[4] * r2 + theta[5] * r4 + theta[8] * r6;
  const double xd = x * radial + 2.0 * theta[6] * x * y + theta[7] * (r2 + 2.0 * x * x);
  const double yd = y * radial + theta[6] * (r2 + 2.0 * y * y) + 2.0 * theta[7] * x * y;
  if (J) {
    const double fx = theta[0], fy = theta[1];
    J->setZero();
    (*J)(0, 0) = xd;
    (*J)(0, 2) = 1.0;
    (*J)(0, 4) = fx * x * r2;
    (*J)(0, 5) = fx * x * r4;
    (*J)(0, 6) = fx * 2.0 * x * y;
    (*J)(0, 7) = fx * (r2 + 2.0 * x * x);
    (*J)(0, 8) = fx * x * r6;
    (*J)(1, 1) = yd;
    (*J)(1, 3) = 1.0;
    (*J)(1, 4) = fy * y * r2;
    (*J)(1, 5) = fy * y * r4;
    (*J)(1, 6) = fy * (r2 + 2.0 * y * y);
    (*J)(1, 7) = fy * 2.0 * x * y;
    (*J)(1, 8) = fy * y * r6;
  }
  return Vec2(theta[0] * xd + theta[2] - s.u, theta[1] * yd + theta[3] - s.v);
}

double sum_squares(const Vec9& theta, const std::vector<Sample>& samples) {
  double sum = 0.0;
  for (const Sample& s : samples) {
    sum += residual(theta, s, nullptr).squaredNorm();
  }
  return sum;
}

/// Levenberg–Marquardt (Marquardt's diagonal scaling) from theta; k3 stays fixed unless
/// with_k3.
Vec9 refine(Vec9 theta, const std::vector<Sample>& samples, bool with_k3) {
  double cost = sum_squares(theta, samples);
  double lambda = 1e-3;
  for (int iteration = 0; iteration < 100; ++iteration) {
    Mat9 A = Mat9::Zero();
    Vec9 g = Vec9::Zero();
    Eigen::Matrix<double, 2, 9> J;
    for (const Sample& s : samples) {
      const Vec2 r = residual(theta, s, &J);
      if (!with_k3) {
        J.col(8).setZero();
      }
      A.noalias() += J.transpose() * J;
      g.noalias() += J.transpose() * r;
    }
    bool improved = false;
    while (lambda < 1e12) {
      Mat9 damped = A;
      damped.diagonal() += lambda * A.diagonal();
      if (!with_k3) {
        damped(8, 8) = 1.0;  // keeps the system regular; the gradient of k3 is zero
      }
      const Vec9 step = damped.ldlt().solve(-g);
      const Vec9 candidate = theta + step;
      const double candidate_cost = sum_squares(candidate, samples);
      if (std::isfinite(candidate_cost) && candidate_cost < cost) {
        const double decrease = (cost - candidate_cost) / cost;
        theta = candidate;
        cost = candidate_cost;
        lambda = std::max(lambda * 0.1, 1e-12);
        improved = decrease > 1e-12;
        break;
      }
      lambda *= 10.0;
    }
    if (!improved) {
      break;
    }
  }
  return theta;
}

}  // namespace

CameraFit fit_camera_to_points(const cv::Mat& points, const std::string& source_name,
                               double min_z) {
  if (points.type() != CV_32FC3) {
    throw InputError(source_name + ": camera fit needs CV_32FC3 points");
  }
  const std::vector<Sample> samples = collect_samples(points, min_z);
  if (samples.size() < 100) {
    throw InputError(source_name + ": only " + std::to_string(samples.size()) +
                     " valid pixels, too few to fit a camera model; add camera.yaml "
                     "(fx, fy, cx, cy, k1, k2, p1, p2, k3)");
  }
  camera::CameraIntrinsics pinhole;
  pinhole.width = points.cols;
  pinhole.height = points.rows;
  if (!fit_line(samples, false, pinhole.fx, pinhole.cx) ||
      !fit_line(samples, true, pinhole.fy, pinhole.cy)) {
    throw InputError(source_name +
                     ": the sensor points do not determine a camera model (degenerate fit); "
                     "add camera.yaml (fx, fy, cx, cy, k1, k2, p1, p2, k3)");
  }
  CameraFit fit;
  fit.pixel_count = samples.size();
  const double count = 2.0 * static_cast<double>(samples.size());
  const Vec9 linear = to_params(pinhole);
  fit.pinhole_rms_px = std::sqrt(sum_squares(linear, samples) / count);
  // Distortion without k3 first; k3 only when it earns its keep (it correlates strongly
  // with k2 over a narrow field of view and extrapolates badly outside it).
  Vec9 refined = refine(linear, samples, false);
  double refined_rms = std::sqrt(sum_squares(refined, samples) / count);
  const Vec9 with_k3 = refine(refined, samples, true);
  const double with_k3_rms = std::sqrt(sum_squares(with_k3, samples) / count);
  if (with_k3.allFinite() && with_k3_rms < (1.0 - kK3MinGain) * refined_rms) {
    refined = with_k3;
    refined_rms = with_k3_rms;
  }
  fit.pinhole = pinhole;
  fit.distortion = refined.allFinite() && refined[0] > 0.0 && refined[1] > 0.0 &&
                   refined_rms < fit.pinhole_rms_px;
  fit.intrinsics = fit.distortion ? from_params(refined, points.cols, points.rows) : pinhole;
  fit.rms_px = fit.distortion ? refined_rms : fit.pinhole_rms_px;
  return fit;
}

double camera_rms_residual(const camera::PinholeCamera& camera, const cv::Mat& points,
                           double min_z) {
  const std::vector<Sample> samples = collect_samples(points, min_z);
  double sum = 0.0;
  std::size_t count = 0;
  for (const Sample& s : samples) {
    const auto pixel = camera.project(Vec3(s.xn, s.yn, 1.0));
    if (pixel) {
      sum += (*pixel - Vec2(s.u, s.v)).squaredNorm();
      ++count;
    }
  }
  return count > 0 ? std::sqrt(sum / (2.0 * static_cast<double>(count))) : 0.0;
}

std::string describe_intrinsics(const camera::CameraIntrinsics& k) {
  char text[256];
  std::snprintf(text, sizeof(text),
                "fx=%.3f fy=%.3f cx=%.3f cy=%.3f k1=%.5g k2=%.5g p1=%.5g p2=%.5g k3=%.5g", k.fx,
                k.fy, k.cx, k.cy, k.k1, k.k2, k.p1, k.p2, k.k3);
  return text;
}

}  // namespace ekfslam::io
