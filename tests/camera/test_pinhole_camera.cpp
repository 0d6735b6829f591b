#include "ekfslam/camera/pinhole_camera.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "ekfslam/core/error.hpp"
#include "ekfslam/core/random.hpp"
#include "support/numerical_jacobian.hpp"

namespace ekfslam::camera {
namespace {

using test::numerical_jacobian;

constexpr int kSamples = 25;  // random points per property

/// An SR4000-like camera: 176×144 px, ~43.6°×34.6° field of view.
CameraIntrinsics sr4000(bool distorted) {
  CameraIntrinsics in;
  in.width = 176;
  in.height = 144;
  in.fx = 220.0;
  in.fy = 225.0;
  in.cx = 88.3;
  in.cy = 71.2;
  if (distorted) {
    in.k1 = -0.28;
    in.k2 = 0.07;
    in.p1 = 1e-3;
    in.p2 = -5e-4;
    in.k3 = 0.0;
  }
  return in;
}

/// A pixel anywhere in the image, corners included.
Vec2 random_pixel(core::RandomSource& rng, const PinholeCamera& camera) {
  return {rng.uniform(-0.5, camera.width() - 0.5), rng.uniform(-0.5, camera.height() - 0.5)};
}

/// A camera-frame point whose pixel lies in (or slightly beyond) the image.
Vec3 random_point(core::RandomSource& rng) {
  const double z = rng.uniform(0.3, 8.0);
  return {rng.uniform(-0.5, 0.5) * z, rng.uniform(-0.4, 0.4) * z, z};
}

// ---------------------------------------------------------------------------------------------
// Properties checked with and without distortion.

class PinholeCameraTest : public ::testing::TestWithParam<bool> {
 protected:
  PinholeCamera camera_{sr4000(GetParam())};
};

INSTANTIATE_TEST_SUITE_P(Distortion, PinholeCameraTest, ::testing::Values(true, false),
                         [](const ::testing::TestParamInfo<bool>& info) {
                           return std::string(info.param ? "Distorted" : "Undistorted");
                         });

TEST_P(PinholeCameraTest, ProjectJacobianMatchesNumerical) {
  core::RandomSource rng(11);
  for (int i = 0; i < kSamples; ++i) {
    const Vec3 p = random_point(rng);
    Mat23 J;
    const std::optional<Vec2> pixel = camera_.project(p, &J);
    ASSERT_TRUE(pixel.has_value());
    EXPECT_TRUE(pixel->isApprox(*camera_.project(p), 1e-15));  // same value without J
    const auto f = [&](const Eigen::VectorXd& x) -> Eigen::VectorXd {
      return *camera_.project(Vec3(x));
    };
    const Eigen::MatrixXd J_num = numerical_jacobian(f, p);
    // Entries are O(fx / Z) ≈ 30–700; central differences are good to ~1e-7 here.
    EXPECT_LT((J - J_num).cwiseAbs().maxCoeff(), 1e-5) << "point " << p.transpose();
  }
}

TEST_P(PinholeCameraTest, DistortJacobianMatchesNumerical) {
  core::RandomSource rng(12);
  for (int i = 0; i < kSamples; ++i) {
    const Vec2 x(rng.uniform(-0.6, 0.6), rng.uniform(-0.5, 0.5));
    Mat2 J;
    const Vec2 distorted = camera_.distort(x, &J);
    EXPECT_TRUE(distorted.isApprox(camera_.distort(x), 1e-15));
    const auto f = [&](const Eigen::VectorXd& v) -> Eigen::VectorXd {
      return camera_.distort(Vec2(v));
    };
    const Eigen::MatrixXd J_num = numerical_jacobian(f, x);
    EXPECT_LT((J - J_num).cwiseAbs().maxCoeff(), 1e-8) << "normalized " << x.transpose();
  }
}

TEST_P(PinholeCameraTest, BackProjectJacobianMatchesNumerical) {
  core::RandomSource rng(13);
  for (const RangeType type : {RangeType::radial, RangeType::z_depth}) {
    for (int i = 0; i < kSamples; ++i) {
      const Vec3 uvr(rng.uniform(-0.5, camera_.width() - 0.5),
                     rng.uniform(-0.5, camera_.height() - 0.5), rng.uniform(0.3, 8.0));
      Mat3 J;
      const std::optional<Vec3> p = camera_.back_project(uvr.head<2>(), uvr.z(), type, &J);
      ASSERT_TRUE(p.has_value());
      const auto f = [&](const Eigen::VectorXd& x) -> Eigen::VectorXd {
        return *camera_.back_project(x.head<2>(), x(2), type);
      };
      // A 1e-3 px step keeps the 1e-9 px undistortion tolerance out of the differences.
      const Eigen::MatrixXd J_num = numerical_jacobian(f, uvr, 1e-3);
      // Pixel columns are O(range / fx) ≈ 1e-3–4e-2 m/px, the range column O(1).
      EXPECT_LT((J - J_num).cwiseAbs().maxCoeff(), 1e-8)
          << (type == RangeType::radial ? "radial" : "z_depth") << " uvr " << uvr.transpose();
    }
  }
}

TEST_P(PinholeCameraTest, UndistortInvertsDistortToSubNanopixel) {
  core::RandomSource rng(14);
  const CameraIntrinsics& in = camera_.intrinsics();
  for (int i = 0; i < kSamples; ++i) {
    // Pixel → normalized → pixel.
    const Vec2 pixel = random_pixel(rng, camera_);
    const std::optional<Vec2> x = camera_.pixel_to_normalized(pixel);
    ASSERT_TRUE(x.has_value());
    const std::optional<Vec2> reprojected = camera_.project(Vec3(x->x(), x->y(), 1.0));
    ASSERT_TRUE(reprojected.has_value());
    EXPECT_LT((*reprojected - pixel).norm(), 1e-9) << "pixel " << pixel.transpose();

    // Normalized → distorted → normalized.
    const Vec2 normalized(rng.uniform(-0.45, 0.45), rng.uniform(-0.35, 0.35));
    const Vec2 distorted = camera_.distort(normalized);
    const std::optional<Vec2> undistorted = camera_.undistort(distorted);
    ASSERT_TRUE(undistorted.has_value());
    const Vec2 error_px =
        (camera_.distort(*undistorted) - distorted).cwiseProduct(Vec2(in.fx, in.fy));
    EXPECT_LT(error_px.norm(), 1e-9);
    EXPECT_LT((*undistorted - normalized).norm(), 1e-10) << "normalized " << normalized.transpose();
  }
}

TEST_P(PinholeCameraTest, BackProjectThenProjectRoundTrips) {
  core::RandomSource rng(15);
  for (const RangeType type : {RangeType::radial, RangeType::z_depth}) {
    for (int i = 0; i < kSamples; ++i) {
      const Vec2 pixel = random_pixel(rng, camera_);
      const double range = rng.uniform(0.3, 8.0);
      const std::optional<Vec3> p = camera_.back_project(pixel, range, type);
      ASSERT_TRUE(p.has_value());
      EXPECT_NEAR(type == RangeType::radial ? p->norm() : p->z(), range, 1e-12);
      const std::optional<Vec2> reprojected = camera_.project(*p);
      ASSERT_TRUE(reprojected.has_value());
      EXPECT_LT((*reprojected - pixel).norm(), 1e-9) << "pixel " << pixel.transpose();
    }
  }
}

TEST_P(PinholeCameraTest, ProjectThenBackProjectRoundTrips) {
  core::RandomSource rng(16);
  for (int i = 0; i < kSamples; ++i) {
    const Vec3 p = random_point(rng);
    const std::optional<Vec2> pixel = camera_.project(p);
    ASSERT_TRUE(pixel.has_value());
    const std::optional<Vec3> from_radial =
        camera_.back_project(*pixel, p.norm(), RangeType::radial);
    const std::optional<Vec3> from_depth = camera_.back_project(*pixel, p.z(), RangeType::z_depth);
    ASSERT_TRUE(from_radial.has_value());
    ASSERT_TRUE(from_depth.has_value());
    // 1e-9 px at the pixel is ~5e-12 on the normalized plane: far below 1e-9 m at 8 m.
    EXPECT_LT((*from_radial - p).norm(), 1e-9) << "point " << p.transpose();
    EXPECT_LT((*from_depth - p).norm(), 1e-9) << "point " << p.transpose();
  }
}

TEST_P(PinholeCameraTest, OpticalAxisProjectsToPrincipalPoint) {
  const CameraIntrinsics& in = camera_.intrinsics();
  for (const double z : {0.01, 1.0, 9.5}) {
    const std::optional<Vec2> pixel = camera_.project(Vec3(0.0, 0.0, z));
    ASSERT_TRUE(pixel.has_value());
    EXPECT_DOUBLE_EQ(pixel->x(), in.cx);
    EXPECT_DOUBLE_EQ(pixel->y(), in.cy);
  }
  const std::optional<Vec3> p = camera_.back_project(Vec2(in.cx, in.cy), 2.5, RangeType::radial);
  ASSERT_TRUE(p.has_value());
  EXPECT_LT((*p - Vec3(0.0, 0.0, 2.5)).norm(), 1e-15);
}

TEST_P(PinholeCameraTest, RadialAndDepthRangesDifferByRayLength) {
  const Vec2 corner(-0.5, -0.5);
  const double range = 3.0;
  const std::optional<Vec3> radial = camera_.back_project(corner, range, RangeType::radial);
  const std::optional<Vec3> depth = camera_.back_project(corner, range, RangeType::z_depth);
  ASSERT_TRUE(radial.has_value());
  ASSERT_TRUE(depth.has_value());
  const Vec2 x = *camera_.pixel_to_normalized(corner);
  const double ray_length = std::sqrt(1.0 + x.squaredNorm());
  EXPECT_GT(ray_length, 1.05);  // the corner ray is well off-axis, so the test can fail
  EXPECT_NEAR(radial->norm(), range, 1e-12);
  EXPECT_NEAR(depth->z(), range, 1e-12);
  EXPECT_LT((*depth - ray_length * *radial).norm(), 1e-12);
}

TEST_P(PinholeCameraTest, RejectsPointsNotInFront) {
  EXPECT_FALSE(camera_.project(Vec3(0.1, 0.2, -1.0)).has_value());
  EXPECT_FALSE(camera_.project(Vec3(0.1, 0.2, 0.0)).has_value());
  EXPECT_FALSE(camera_.project(Vec3(0.0, 0.0, 1e-10)).has_value());
  EXPECT_FALSE(camera_.project(Vec3(std::nan(""), 0.0, 1.0)).has_value());
  EXPECT_TRUE(camera_.project(Vec3(0.0, 0.0, 1e-8)).has_value());
}

TEST_P(PinholeCameraTest, RejectsInvalidRanges) {
  const Vec2 pixel(40.0, 30.0);
  for (const RangeType type : {RangeType::radial, RangeType::z_depth}) {
    EXPECT_FALSE(camera_.back_project(pixel, 0.0, type).has_value());
    EXPECT_FALSE(camera_.back_project(pixel, -1.0, type).has_value());
    EXPECT_FALSE(camera_.back_project(pixel, std::nan(""), type).has_value());
    EXPECT_FALSE(
        camera_.back_project(pixel, std::numeric_limits<double>::infinity(), type).has_value());
    EXPECT_TRUE(camera_.back_project(pixel, 1.0, type).has_value());
  }
}

TEST_P(PinholeCameraTest, InImageUsesPixelCentres) {
  const double w = camera_.width();
  const double h = camera_.height();
  EXPECT_TRUE(camera_.in_image(Vec2(-0.5, -0.5)));
  EXPECT_TRUE(camera_.in_image(Vec2(w - 0.5, h - 0.5)));
  EXPECT_FALSE(camera_.in_image(Vec2(-0.501, 10.0)));
  EXPECT_FALSE(camera_.in_image(Vec2(10.0, h - 0.499)));
  EXPECT_FALSE(camera_.in_image(Vec2(w, 10.0)));
  EXPECT_TRUE(camera_.in_image(Vec2(1.5, 10.0), 2.0));
  EXPECT_FALSE(camera_.in_image(Vec2(1.4, 10.0), 2.0));
  EXPECT_FALSE(camera_.in_image(Vec2(10.0, h - 2.4), 2.0));
  EXPECT_FALSE(camera_.in_image(Vec2(std::nan(""), 10.0)));
}

// ---------------------------------------------------------------------------------------------
// Known values and configuration.

TEST(PinholeCamera, ProjectsWithoutDistortionAsThePinholeFormula) {
  const PinholeCamera camera(sr4000(false));
  EXPECT_FALSE(camera.has_distortion());
  const std::optional<Vec2> pixel = camera.project(Vec3(1.0, -0.5, 4.0));
  ASSERT_TRUE(pixel.has_value());
  EXPECT_NEAR(pixel->x(), 220.0 * 0.25 + 88.3, 1e-12);
  EXPECT_NEAR(pixel->y(), 225.0 * -0.125 + 71.2, 1e-12);
  const std::optional<Vec2> x = camera.pixel_to_normalized(Vec2(10.0, 20.0));
  ASSERT_TRUE(x.has_value());
  EXPECT_NEAR(x->x(), (10.0 - 88.3) / 220.0, 1e-15);
  EXPECT_NEAR(x->y(), (20.0 - 71.2) / 225.0, 1e-15);
}

TEST(PinholeCamera, DistortsAsTheBrownConradyFormula) {
  const PinholeCamera camera(sr4000(true));
  EXPECT_TRUE(camera.has_distortion());
  // x' = 0.3, y' = -0.2: r² = 0.13, radial = 1 - 0.28·0.13 + 0.07·0.0169 = 0.964783.
  const Vec2 distorted = camera.distort(Vec2(0.3, -0.2));
  const double radial = 1.0 - 0.28 * 0.13 + 0.07 * 0.13 * 0.13;
  EXPECT_NEAR(distorted.x(), 0.3 * radial + 2e-3 * 0.3 * -0.2 - 5e-4 * (0.13 + 0.18), 1e-15);
  EXPECT_NEAR(distorted.y(), -0.2 * radial + 1e-3 * (0.13 + 0.08) - 1e-3 * 0.3 * -0.2, 1e-15);
}

TEST(PinholeCamera, UndistortFailsBeyondTheFold) {
  // With k1 < 0 alone, r(1 + k1 r²) peaks at r_d ≈ 0.73: a distorted radius of 2 is not
  // reached by any ray (its only root has the opposite direction, past the fold).
  CameraIntrinsics in = sr4000(false);
  in.k1 = -0.28;
  const PinholeCamera camera(in);
  EXPECT_FALSE(camera.undistort(Vec2(2.0, 0.0)).has_value());
  EXPECT_FALSE(camera.undistort(Vec2(std::nan(""), 0.0)).has_value());
  EXPECT_TRUE(camera.undistort(Vec2(0.5, 0.0)).has_value());
}

TEST(PinholeCamera, ProjectRejectsPointsBeyondTheFold) {
  // With k1 = -0.28 alone, d/dr [r (1 + k1 r²)] = 1 + 3 k1 r² vanishes at r ≈ 1.09: a ray
  // farther off-axis would be drawn back towards the centre, so it is not imaged.
  CameraIntrinsics in = sr4000(false);
  in.k1 = -0.28;
  const PinholeCamera camera(in);
  EXPECT_TRUE(camera.project(Vec3(0.8, 0.0, 1.0)).has_value());
  EXPECT_FALSE(camera.project(Vec3(1.5, 0.0, 1.0)).has_value());
  EXPECT_FALSE(camera.project(Vec3(0.0, -2.0, 1.0)).has_value());
}

TEST(PinholeCamera, ValidateRejectsBadIntrinsics) {
  EXPECT_NO_THROW(validate(sr4000(true)));
  const double nan = std::nan("");
  const double inf = std::numeric_limits<double>::infinity();
  const struct {
    const char* field;
    void (*spoil)(CameraIntrinsics&, double, double);
  } cases[] = {
      {"width", [](CameraIntrinsics& in, double, double) { in.width = 0; }},
      {"height", [](CameraIntrinsics& in, double, double) { in.height = -4; }},
      {"fx", [](CameraIntrinsics& in, double, double) { in.fx = 0.0; }},
      {"fy", [](CameraIntrinsics& in, double, double) { in.fy = -200.0; }},
      {"fx", [](CameraIntrinsics& in, double n, double) { in.fx = n; }},
      {"cx", [](CameraIntrinsics& in, double n, double) { in.cx = n; }},
      {"cy", [](CameraIntrinsics& in, double, double i) { in.cy = i; }},
      {"k1", [](CameraIntrinsics& in, double, double i) { in.k1 = -i; }},
      {"k2", [](CameraIntrinsics& in, double n, double) { in.k2 = n; }},
      {"p1", [](CameraIntrinsics& in, double n, double) { in.p1 = n; }},
      {"p2", [](CameraIntrinsics& in, double, double i) { in.p2 = i; }},
      {"k3", [](CameraIntrinsics& in, double n, double) { in.k3 = n; }},
  };
  for (const auto& c : cases) {
    CameraIntrinsics in = sr4000(true);
    c.spoil(in, nan, inf);
    try {
      validate(in);
      ADD_FAILURE() << "validate accepted a bad " << c.field;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(c.field), std::string::npos) << e.what();
    }
    EXPECT_THROW(PinholeCamera{in}, InputError) << c.field;
  }
}

}  // namespace
}  // namespace ekfslam::camera
