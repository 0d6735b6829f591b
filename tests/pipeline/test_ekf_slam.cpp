#include "ekfslam/pipeline/ekf_slam.hpp"

#include <gtest/gtest.h>

#include <Eigen/LU>

#include <fstream>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <set>

#include "ekfslam/pipeline/run_sequence.hpp"
#include "support/test_data.hpp"
#include "support/wall_dataset.hpp"

namespace ekfslam::pipeline {
namespace {

// Collects every step of a run.
class Steps : public RunObserver {
 public:
  void on_step(std::size_t, const StepResult& step) override { steps.push_back(step); }
  void on_frame_error(std::size_t, double, const std::string&) override { ++errors; }
  std::vector<StepResult> steps;
  std::size_t errors = 0;
};

class EkfOnWall : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new test::ScratchDir("ekf_wall");
    test::write_wall_dataset(dir_->path() / "wall", 20);
  }
  static void TearDownTestSuite() { delete dir_; }

  static Steps run(const std::string& method, const MethodConfig& config = {},
                   std::uint64_t seed = 0, const std::string& name = "wall",
                   bool record_features = false) {
    const auto dataset = io::open_dataset(dir_->path() / name);
    const auto estimator = make_estimator(method, config, initial_pose(*dataset, 0, {}), seed);
    estimator->set_record_features(record_features);
    Steps steps;
    run_sequence(*dataset, *estimator, {}, steps);
    return steps;
  }

  static double final_error(const Steps& s) {
    const auto truth = io::read_tum_trajectory(dir_->path() / "wall" / "groundtruth.txt");
    return (s.steps.back().T_world_cam.t - truth.back().T_world_cam.t).norm();
  }

  static test::ScratchDir* dir_;
};
test::ScratchDir* EkfOnWall::dir_ = nullptr;

TEST_F(EkfOnWall, BothMethodsTrackTheWallAndReportTheirStages) {
  for (const char* method : {"ekf", "ekf-fr"}) {
    const Steps s = run(method);
    ASSERT_EQ(s.steps.size(), 20u) << method;
    // 19 steps of ~2 cm at 2 cm range noise (vro ends ~2 cm off over this stretch).
    EXPECT_LT(final_error(s), 0.04) << method;
    const StepResult& step = s.steps[10];
    ASSERT_TRUE(step.filter.has_value());
    EXPECT_GT(step.filter->predicted_visible, 20u) << method;
    EXPECT_GT(step.filter->icms, 10u) << method;
    EXPECT_GT(step.filter->liis, 10u) << method;
    EXPECT_LE(step.filter->map_size, 50u);
    ASSERT_TRUE(step.pose_covariance.has_value());
    EXPECT_GT((*step.pose_covariance)(0, 0), 0.0);
    for (const StepResult& each : s.steps) {
      EXPECT_TRUE(each.T_world_cam.t.allFinite() && each.T_world_cam.q.allFinite());
    }
  }
}

TEST_F(EkfOnWall, TheRobocentricFrameTracksAndReportsTheMapInTheWorld) {
  // ekf.frame: robocentric (the default) re-anchors the state at every step; the poses, their
  // covariance and the map still come out in the world frame, close to the world-frame
  // filter's (SPEC §3, config/paper.yaml).
  MethodConfig robocentric;
  robocentric.ekf.frame = FilterFrame::robocentric;
  MethodConfig world_frame;
  world_frame.ekf.frame = FilterFrame::world;
  for (const char* method : {"ekf", "ekf-fr"}) {
    const auto dataset = io::open_dataset(dir_->path() / "wall");
    const auto world = make_estimator(method, world_frame, initial_pose(*dataset, 0, {}), 0);
    const auto anchored = make_estimator(method, robocentric, initial_pose(*dataset, 0, {}), 0);
    Steps w;
    Steps a;
    run_sequence(*dataset, *world, {}, w);
    run_sequence(*dataset, *anchored, {}, a);
    ASSERT_EQ(a.steps.size(), 20u) << method;
    EXPECT_LT(final_error(a), 0.04) << method;
    for (const StepResult& step : a.steps) {  // the state stays healthy (SPEC §8)
      EXPECT_NE(step.filter->reset_reason, "covariance") << method;
      EXPECT_NE(step.filter->reset_reason, "non_finite") << method;
    }
    for (std::size_t k = 0; k < a.steps.size(); ++k) {
      EXPECT_LT((a.steps[k].T_world_cam.t - w.steps[k].T_world_cam.t).norm(), 0.02) << k;
      const double trace_a = a.steps[k].pose_covariance->topLeftCorner<3, 3>().trace();
      const double trace_w = w.steps[k].pose_covariance->topLeftCorner<3, 3>().trace();
      EXPECT_GT(trace_a, 0.1 * trace_w) << k;
      EXPECT_LT(trace_a, 10.0 * trace_w) << k;
    }
    std::map<std::uint64_t, MapFeature> world_map;
    for (const MapFeature& f : world->map()) {
      world_map[f.id] = f;
    }
    std::size_t compared = 0;
    for (const MapFeature& f : anchored->map()) {
      const auto it = world_map.find(f.id);
      if (it == world_map.end()) {
        continue;
      }
      ++compared;
      EXPECT_LT((f.p_world_feature - it->second.p_world_feature).norm(), 0.05) << f.id;
      EXPECT_GT(f.covariance.trace(), 0.1 * it->second.covariance.trace()) << f.id;
      EXPECT_LT(f.covariance.trace(), 10.0 * it->second.covariance.trace()) << f.id;
    }
    EXPECT_GT(compared, 10u) << method;
  }
}

TEST_F(EkfOnWall, ObservingRangesUpdatesWithTheInliersRangesAndStillTracks) {
  MethodConfig with_range;
  with_range.ekf.observe_range = true;
  for (const char* method : {"ekf", "ekf-fr"}) {
    const Steps s = run(method, with_range);
    ASSERT_EQ(s.steps.size(), 20u) << method;
    EXPECT_LT(final_error(s), 0.04) << method;
    std::size_t used = 0;
    std::size_t inliers = 0;
    for (const StepResult& step : s.steps) {
      ASSERT_TRUE(step.filter.has_value());
      EXPECT_LE(step.filter->range_updates + step.filter->range_rejected,
                step.filter->liis + step.filter->hiis);
      used += step.filter->range_updates;
      inliers += step.filter->liis + step.filter->hiis;
    }
    // Most inliers' ranges agree with the map (the wall's range noise is the model's).
    EXPECT_GT(used, inliers / 2) << method;
  }
  // Off by default: no range update.
  for (const StepResult& step : run("ekf").steps) {
    EXPECT_EQ(step.filter->range_updates + step.filter->range_rejected, 0u);
  }
}

TEST_F(EkfOnWall, TheIteratedUpdateTracksAndCountsItsLinearizations) {
  // ekf.update_iterations 3 (filter/ekf_update.hpp): both partial updates relinearize; the
  // step's diagnostics count the linearizations, 1–3 per update.
  MethodConfig iterated;
  iterated.ekf.update.max_iterations = 3;
  for (const char* method : {"ekf", "ekf-fr"}) {
    const Steps s = run(method, iterated);
    ASSERT_EQ(s.steps.size(), 20u) << method;
    EXPECT_LT(final_error(s), 0.04) << method;
    std::size_t relinearized = 0;
    for (const StepResult& step : s.steps) {
      ASSERT_TRUE(step.filter.has_value());
      const FilterDiagnostics& f = *step.filter;
      const std::size_t updates =
          (f.update == UpdateOutcome::updated ? 1u : 0u) + (f.hiis > 0 ? 1u : 0u);
      EXPECT_GE(f.update_iterations, updates) << method;
      EXPECT_LE(f.update_iterations, 3 * updates) << method;
      relinearized += f.update_iterations > updates ? 1 : 0;
    }
    EXPECT_GT(relinearized, 0u) << method;
  }
  // Off by default (one linearization, the EKF update): nothing counted.
  for (const StepResult& step : run("ekf").steps) {
    EXPECT_EQ(step.filter->update_iterations, 0u);
  }
}

TEST_F(EkfOnWall, AnOverestimatedCovarianceMakesEkfFrResetAndEkfNot) {
  // A pixel σ ten times the real one: every stable feature's NIS falls below the paper's
  // lower bound (a left failure), so ekf-fr resets; ekf ignores it.
  MethodConfig pessimistic;
  pessimistic.ekf.update.pixel_sigma_px = 10.0;
  pessimistic.ekf.keypoint_noise.enabled = false;  // not measured: kept at 10 px
  std::size_t resets_fr = 0, resets_ekf = 0;
  for (const StepResult& step : run("ekf-fr", pessimistic).steps) {
    resets_fr += step.filter->reset ? 1 : 0;
    if (step.filter->reset) {
      EXPECT_EQ(step.filter->reset_reason, "consistency");
      EXPECT_TRUE(step.filter->tested);
      EXPECT_LE(step.filter->pass_ratio, 0.7);
    }
  }
  for (const StepResult& step : run("ekf", pessimistic).steps) {
    resets_ekf += step.filter->reset ? 1 : 0;
  }
  EXPECT_GT(resets_fr, 0u);
  EXPECT_EQ(resets_ekf, 0u);
}

TEST_F(EkfOnWall, AResetKeepsTheDriftBeforeItInTheReportedCovariance) {
  // A new process treats its start as exact; the reported world covariance adds the
  // anchor's own (world_pose_covariance.hpp), so it does not collapse at a reset.
  MethodConfig pessimistic;
  pessimistic.ekf.update.pixel_sigma_px = 10.0;
  pessimistic.ekf.keypoint_noise.enabled = false;  // not measured: kept at 10 px
  const Steps s = run("ekf-fr", pessimistic);
  std::size_t resets = 0;
  for (std::size_t k = 1; k < s.steps.size(); ++k) {
    if (!s.steps[k].filter->reset) {
      continue;
    }
    ++resets;
    const double before = s.steps[k - 1].pose_covariance->topLeftCorner<3, 3>().trace();
    const double after = s.steps[k].pose_covariance->topLeftCorner<3, 3>().trace();
    EXPECT_GE(after, before) << "step " << k;
  }
  EXPECT_GT(resets, 0u);
}

TEST_F(EkfOnWall, VroReportsItsDeadReckoningCovarianceGrowingStepByStep) {
  const Steps s = run("vro");
  ASSERT_EQ(s.steps.size(), 20u);
  EXPECT_TRUE(s.steps[0].pose_covariance->isZero(0.0));  // the first pose is given
  for (std::size_t k = 1; k < s.steps.size(); ++k) {
    const double before = s.steps[k - 1].pose_covariance->topLeftCorner<3, 3>().trace();
    const double after = s.steps[k].pose_covariance->topLeftCorner<3, 3>().trace();
    EXPECT_GT(after, before) << "step " << k;
  }
}

TEST_F(EkfOnWall, SameSeedSameTrajectory) {
  const Steps a = run("ekf-fr", {}, 4);
  const Steps b = run("ekf-fr", {}, 4);
  ASSERT_EQ(a.steps.size(), b.steps.size());
  for (std::size_t i = 0; i < a.steps.size(); ++i) {
    EXPECT_EQ(a.steps[i].T_world_cam.t, b.steps[i].T_world_cam.t) << i;
  }
}

TEST_F(EkfOnWall, RecordedFeaturesAgreeWithTheStepsCountsAndChangeNothing) {
  // The paper's fixed σ (1 px, far above what the rendered keypoints carry) makes ekf-fr
  // reset, so that the check covers a reset's rerun too.
  MethodConfig fixed_sigma;
  fixed_sigma.ekf.keypoint_noise.enabled = false;
  std::size_t resets = 0;
  for (const char* method : {"ekf", "ekf-fr"}) {
    const Steps plain = run(method, fixed_sigma);
    const Steps recorded = run(method, fixed_sigma, 0, "wall", true);
    ASSERT_EQ(plain.steps.size(), recorded.steps.size());
    for (std::size_t k = 0; k < plain.steps.size(); ++k) {
      EXPECT_EQ(plain.steps[k].T_world_cam.t, recorded.steps[k].T_world_cam.t) << method << k;
      EXPECT_TRUE(plain.steps[k].filter->features.empty());
      EXPECT_TRUE(plain.steps[k].vro_inlier_pixels.empty());
      const FilterDiagnostics& d = *recorded.steps[k].filter;
      resets += d.reset ? 1 : 0;
      ASSERT_EQ(d.features.size(), d.map_size) << method << k;
      std::set<std::uint64_t> ids;
      std::map<FeatureStatus, std::size_t> count;
      for (const FeatureRecord& f : d.features) {
        ids.insert(f.id);
        ++count[f.status];
        EXPECT_TRUE(f.p_world_feature.allFinite());
        if (f.status != FeatureStatus::not_predicted) {
          EXPECT_GT(f.S.determinant(), 0.0);
          EXPECT_GT(f.S(0, 0), 0.0);
          EXPECT_GE(f.predicted_pixel.x(), -0.5);
          EXPECT_LE(f.predicted_pixel.x(), 175.5);
        }
      }
      EXPECT_EQ(ids.size(), d.features.size()) << "ids are unique";
      EXPECT_EQ(d.features.size() - count[FeatureStatus::not_predicted], d.predicted_visible)
          << method << k;
      EXPECT_EQ(count[FeatureStatus::low_innovation_inlier], d.liis) << method << k;
      EXPECT_EQ(count[FeatureStatus::high_innovation_inlier], d.hiis) << method << k;
      EXPECT_EQ(count[FeatureStatus::outlier] + d.liis + d.hiis, d.icms) << method << k;
      EXPECT_EQ(recorded.steps[k].vro_inlier_pixels.size(), recorded.steps[k].inliers);
    }
  }
  EXPECT_GT(resets, 0u) << "the check should cover a reset's rerun too";
  for (const StepResult& step : run("vro", {}, 0, "wall", true).steps) {
    EXPECT_EQ(step.vro_inlier_pixels.size(), step.inliers);
  }
}

TEST_F(EkfOnWall, ABlankFrameIsAVroFailureAndEkfFrStartsAnewAfterIt) {
  const auto blank_dir = dir_->path() / "wall_blank";
  std::filesystem::copy(dir_->path() / "wall", blank_dir, std::filesystem::copy_options::recursive);
  const auto png = blank_dir / "intensity" / "000008.png";
  ASSERT_TRUE(std::filesystem::exists(png));
  cv::Mat image = cv::imread(png.string(), cv::IMREAD_UNCHANGED);
  image.setTo(cv::Scalar(0));
  cv::imwrite(png.string(), image);

  const Steps s = run("ekf-fr", {}, 0, "wall_blank");
  ASSERT_EQ(s.steps.size(), 20u);
  EXPECT_TRUE(s.steps[8].vro_failed);
  EXPECT_TRUE(s.steps[8].odometry_failed() && !s.steps[8].repeated_frame());
  ASSERT_TRUE(s.steps[9].filter.has_value());
  EXPECT_TRUE(s.steps[9].filter->reset);
  EXPECT_EQ(s.steps[9].filter->reset_reason, "vro_failure");
  // The step after the blank frame spans it, so the track goes on.
  EXPECT_LT(final_error(s), 0.05);

  // ekf.reset_after_vro_failure: false keeps the map through the failure: no reset at all
  // (the wall's NIS test passes throughout), the same track.
  MethodConfig keep;
  keep.ekf.reset_after_vro_failure = false;
  const Steps kept = run("ekf-fr", keep, 0, "wall_blank");
  ASSERT_EQ(kept.steps.size(), 20u);
  EXPECT_TRUE(kept.steps[8].vro_failed);
  for (const StepResult& step : kept.steps) {
    ASSERT_TRUE(step.filter.has_value());
    EXPECT_FALSE(step.filter->reset) << "step at " << step.timestamp;
  }
  EXPECT_LT(final_error(kept), 0.05);
}

TEST_F(EkfOnWall, ARepeatedFrameHoldsThePoseAndResetsNothing) {
  // Frame 8 repeats frame 7 byte for byte (as 7-Scenes' duplicated frames do): no new
  // measurement, so neither method predicts, updates or resets there, and frame 9 is
  // matched across it.
  const auto repeated_dir = dir_->path() / "wall_repeated";
  std::filesystem::copy(dir_->path() / "wall", repeated_dir,
                        std::filesystem::copy_options::recursive);
  for (const char* folder : {"intensity", "range", "confidence"}) {
    const auto from = repeated_dir / folder / "000007.png";
    ASSERT_TRUE(std::filesystem::exists(from)) << from;
    std::filesystem::copy_file(from, repeated_dir / folder / "000008.png",
                               std::filesystem::copy_options::overwrite_existing);
  }
  for (const std::string method : {"ekf", "ekf-fr"}) {
    const Steps s = run(method, {}, 0, "wall_repeated");
    ASSERT_EQ(s.steps.size(), 20u) << method;
    EXPECT_TRUE(s.steps[8].vro_failed) << method;
    EXPECT_EQ(s.steps[8].vro_status, "frozen_frame") << method;
    EXPECT_TRUE(s.steps[8].repeated_frame() && !s.steps[8].odometry_failed()) << method;
    EXPECT_FALSE(s.steps[9].repeated_frame() || s.steps[9].odometry_failed()) << method;
    EXPECT_EQ(s.steps[8].T_world_cam.t, s.steps[7].T_world_cam.t) << method;
    for (const StepResult& step : s.steps) {
      ASSERT_TRUE(step.filter.has_value()) << method;
      EXPECT_FALSE(step.filter->reset && step.filter->reset_reason == "vro_failure")
          << method << " step at " << step.timestamp;
    }
    EXPECT_LT(final_error(s), 0.05) << method;
  }
  // The run's summary counts it as a repeated frame, not as an odometry failure.
  for (const std::string method : {"vro", "ekf-fr"}) {
    const auto dataset = io::open_dataset(repeated_dir);
    const auto estimator = make_estimator(method, {}, initial_pose(*dataset, 0, {}), 0);
    Steps steps;
    const RunSummary summary = run_sequence(*dataset, *estimator, {}, steps);
    EXPECT_EQ(summary.repeated_frames, 1u) << method;
    EXPECT_EQ(summary.vro_failures, 0u) << method;
  }
}

}  // namespace
}  // namespace ekfslam::pipeline
