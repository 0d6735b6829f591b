// The presets in config/: each parses, and paper.yaml switches every extension beyond the
// paper off (docs/method.md).

#include <gtest/gtest.h>

#include <filesystem>

#include "ekfslam/config/config.hpp"

namespace ekfslam::config {
namespace {

const std::filesystem::path kConfigDir = EKFSLAM_CONFIG_DIR;

TEST(Presets, EveryPresetParses) {
  std::size_t presets = 0;
  for (const auto& entry : std::filesystem::directory_iterator(kConfigDir)) {
    if (entry.path().extension() == ".yaml") {
      EXPECT_NO_THROW(load_config(entry.path())) << entry.path();
      ++presets;
    }
  }
  EXPECT_GE(presets, 2u);
}

TEST(Presets, PaperSwitchesEveryExtensionOff) {
  const Config defaults;
  const Config paper = load_config(kConfigDir / "paper.yaml");
  const frontend::VroConfig& vro = paper.method.vro;
  const pipeline::EkfSlamConfig& ekf = paper.method.ekf;
  EXPECT_EQ(vro.features.detection_max_width, 0);
  EXPECT_EQ(vro.features.min_keypoints, 0);
  EXPECT_EQ(vro.features.depth_edge_radius_px, 0);
  EXPECT_EQ(vro.features.intensity.range_compensation, frontend::RangeCompensation::none);
  EXPECT_EQ(defaults.method.vro.features.intensity.range_compensation,
            frontend::RangeCompensation::automatic);
  EXPECT_EQ(vro.features.max_keypoints_per_kilopixel, 0.0);  // (off by default too)
  EXPECT_EQ(vro.retry_ratio, 0.0);
  EXPECT_FALSE(vro.guided_retry);
  EXPECT_EQ(vro.failure_motion, frontend::FailureMotion::zero);
  EXPECT_EQ(vro.fit, frontend::VroFit::horn);
  EXPECT_EQ(ekf.min_icms_for_update, 0u);
  EXPECT_EQ(ekf.min_liis_for_update, 0u);
  EXPECT_FALSE(ekf.odometry_check);  // (off by default too)
  EXPECT_FALSE(ekf.observe_range);
  EXPECT_EQ(ekf.frame, pipeline::FilterFrame::world);
  EXPECT_EQ(ekf.shared_odometry, pipeline::SharedOdometry::ignore);
  EXPECT_EQ(ekf.map_descriptor, pipeline::MapDescriptor::first);
  EXPECT_EQ(defaults.method.ekf.frame, pipeline::FilterFrame::robocentric);
  EXPECT_FALSE(ekf.keypoint_noise.enabled);
  EXPECT_TRUE(defaults.method.ekf.keypoint_noise.enabled);
  EXPECT_FALSE(ekf.keypoint_drift.enabled);  // (off by default too)
  EXPECT_EQ(ekf.landmark_drift_px, 0.0);
  EXPECT_EQ(ekf.consistency.bounds, filter::ConsistencyBounds::paper);
  EXPECT_EQ(ekf.update.max_iterations, 1u);  // the EKF update (the default too)
  // The paper's parameters themselves are the defaults.
  EXPECT_EQ(ekf.update.pixel_sigma_px, defaults.method.ekf.update.pixel_sigma_px);
  EXPECT_EQ(ekf.ransac.hii_gate_probability, defaults.method.ekf.ransac.hii_gate_probability);
  EXPECT_EQ(vro.matching.ratio, defaults.method.vro.matching.ratio);
}

}  // namespace
}  // namespace ekfslam::config
