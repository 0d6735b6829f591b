// Fault injection on whole sequences: broken ToF datasets built on the fly from the wall
// scene, run through ekf-fr with run_sequence() and the RunWriter. For every fault the run
// finishes, every readable frame gets a pose, the log flags the broken frames, no NaN
// reaches trajectory.txt, log.jsonl or summary.json, and the error stays below the bounds
// of docs/robustness.md from the fault on.

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <functional>
#include <limits>
#include <nlohmann/json.hpp>
#include <numbers>
#include <string>
#include <vector>

#include "ekfslam/core/quaternion.hpp"
#include "ekfslam/io/text_fields.hpp"
#include "ekfslam/pipeline/run_sequence.hpp"
#include "ekfslam/pipeline/run_writer.hpp"
#include "faults/faulty_dataset.hpp"
#include "support/test_data.hpp"
#include "support/wall_dataset.hpp"

namespace ekfslam::test {
namespace {

namespace fs = std::filesystem;

constexpr int kFrames = 30;         // 3 s at 10 frames/s, 0.66 m of wall-scene trajectory
constexpr std::size_t kFault = 12;  // the first broken frame
// The bounds of docs/robustness.md: the error of every pose from the fault on, against the
// ground truth (the run starts at the true first pose, so no alignment).
constexpr double kMaxPositionErrorM = 0.06;
constexpr double kMaxRotationErrorDeg = 2.0;

/// How a scenario breaks the sequence; each step is optional.
struct Scenario {
  std::string name;
  /// Changes the ground truth the frames are rendered from (a pose jump).
  std::function<void(io::Trajectory&)> move;
  /// Changes the rendered frames before they are written.
  std::function<void(std::vector<io::Frame>&)> break_frames;
  /// Changes the written files.
  std::function<void(const fs::path&)> break_files;
  /// Changes frames after loading (what a ToF folder cannot store).
  FaultyDataset::Fault break_loaded = [](std::size_t, io::Frame&) {};
  /// Log line index → the flag it must carry: "frame_error", "frames_dropped" or a
  /// vro_status.
  std::vector<std::pair<std::size_t, std::string>> flagged;
};

void PrintTo(const Scenario& scenario, std::ostream* os) {
  *os << scenario.name;
}

std::string scenario_name(const ::testing::TestParamInfo<Scenario>& info) {
  return info.param.name;
}

void set_intensity(io::Frame& frame, int value) {
  frame.intensity.setTo(cv::Scalar(value));
}

// After loading frame `index`: the range of its columns [0, last_column) set to `value`.
FaultyDataset::Fault range_fault(std::size_t index, float value, int last_column) {
  return [=](std::size_t i, io::Frame& frame) {
    if (i == index) {
      frame.range.colRange(0, last_column).setTo(cv::Scalar(value));
    }
  };
}

std::vector<Scenario> scenarios() {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  std::vector<Scenario> all;
  {
    Scenario s;  // the control: nothing broken, nothing flagged
    s.name = "NoFault";
    all.push_back(s);
  }
  {
    Scenario s;
    s.name = "DroppedFrames";
    s.break_frames = [](std::vector<io::Frame>& frames) {
      frames.erase(frames.begin() + kFault, frames.begin() + kFault + 4);
    };
    s.flagged = {{kFault, "frames_dropped"}};
    all.push_back(s);
  }
  {
    Scenario s;
    s.name = "CorruptPng";
    s.break_files = [](const fs::path& dir) {
      std::ofstream(dir / "intensity" / "000012.png", std::ios::binary) << "\x89PNG\r\n garbage";
    };
    s.flagged = {{kFault, "frame_error"}};
    all.push_back(s);
  }
  {
    Scenario s;
    s.name = "ZeroRange";
    s.break_frames = [](std::vector<io::Frame>& frames) { frames[kFault].range.setTo(0.0f); };
    s.flagged = {{kFault, "too_few_keypoints"}};
    all.push_back(s);
  }
  {
    Scenario s;
    s.name = "SaturatedAndBlackIntensity";
    s.break_frames = [](std::vector<io::Frame>& frames) {
      set_intensity(frames[kFault], 65535);
      set_intensity(frames[kFault + 3], 0);
    };
    s.flagged = {{kFault, "too_few_keypoints"}, {kFault + 3, "too_few_keypoints"}};
    all.push_back(s);
  }
  {
    Scenario s;
    s.name = "FrozenSensor";
    s.break_frames = [](std::vector<io::Frame>& frames) {
      for (std::size_t k : {kFault, kFault + 1}) {  // the images of kFault − 1, new timestamps
        frames[k].intensity = frames[kFault - 1].intensity.clone();
        frames[k].range = frames[kFault - 1].range.clone();
        frames[k].confidence = frames[kFault - 1].confidence.clone();
      }
    };
    s.flagged = {{kFault, "frozen_frame"}, {kFault + 1, "frozen_frame"}};
    all.push_back(s);
  }
  {
    Scenario s;
    s.name = "NanRange";
    const int width = sim::sr4000_nominal_intrinsics().width;
    const auto whole = range_fault(kFault, nan, width);
    const auto half = range_fault(kFault + 3, nan, width / 2);
    s.break_loaded = [=](std::size_t i, io::Frame& frame) {
      whole(i, frame);
      half(i, frame);
    };
    s.flagged = {{kFault, "too_few_keypoints"}};
    all.push_back(s);
  }
  {
    Scenario s;
    s.name = "NegativeRange";
    s.break_loaded = [](std::size_t i, io::Frame& frame) {
      if (i == kFault) {
        frame.range = -frame.range;
      }
    };
    s.flagged = {{kFault, "too_few_keypoints"}};
    all.push_back(s);
  }
  {
    Scenario s;
    s.name = "PoseJump90Degrees";
    s.move = [](io::Trajectory& truth) {  // a sudden quarter turn about the optical axis
      const Quat roll = core::quat_from_rotation_vector(Vec3(0.0, 0.0, std::numbers::pi / 2));
      for (std::size_t k = kFault; k < truth.size(); ++k) {
        truth[k].T_world_cam.q = core::quat_multiply(truth[k].T_world_cam.q, roll);
      }
    };
    all.push_back(s);
  }
  return all;
}

/// The files of a finished run, parsed.
struct RunFiles {
  io::Trajectory trajectory;
  std::vector<nlohmann::json> log;
  nlohmann::json summary;
};

nlohmann::json parse_json(const std::string& text, const std::string& what) {
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    ADD_FAILURE() << what << " is not JSON: " << e.what() << "\n" << text;
    return {};
  }
}

RunFiles read_run(const fs::path& out) {
  RunFiles files;
  files.trajectory = io::read_tum_trajectory(out / "trajectory.txt");  // throws on NaN
  std::ifstream log(out / "log.jsonl");
  for (std::string line; std::getline(log, line);) {
    files.log.push_back(parse_json(line, "a log.jsonl line"));
  }
  files.summary = parse_json(io::read_file_text(out / "summary.json").value_or(""), "summary");
  return files;
}

/// JSON has no NaN: nlohmann writes a non-finite number as null. None may appear.
void expect_no_null(const nlohmann::json& j, const std::string& where) {
  if (j.is_null()) {
    ADD_FAILURE() << "null (a non-finite number) at " << where;
  }
  if (j.is_structured()) {
    for (const auto& [key, value] : j.items()) {
      expect_no_null(value, where + "/" + key);
    }
  }
}

bool has_flag(const nlohmann::json& line, const std::string& flag) {
  if (flag == "frame_error" || flag == "frames_dropped") {
    return line.contains(flag) && line[flag] != 0;
  }
  return line.value("vro_failed", false) && line.value("vro_status", "") == flag;
}

class SequenceFault : public ::testing::TestWithParam<Scenario> {};

TEST_P(SequenceFault, RunFinishesFlagsTheFaultAndStaysBounded) {
  const Scenario& scenario = GetParam();
  ScratchDir dir("faults");
  io::Trajectory truth = sim::wall_trajectory(kFrames);
  if (scenario.move) {
    scenario.move(truth);
  }
  std::vector<io::Frame> frames = render_wall_frames(truth);
  if (scenario.break_frames) {
    scenario.break_frames(frames);
  }
  const fs::path data = dir.path() / "data";
  io::write_tof_folder(data, sim::sr4000_nominal_intrinsics(), camera::RangeType::radial, frames,
                       truth);
  if (scenario.break_files) {
    scenario.break_files(data);
  }

  const FaultyDataset dataset(io::open_dataset(data), scenario.break_loaded);
  const auto estimator =
      pipeline::make_estimator("ekf-fr", {}, pipeline::initial_pose(dataset, 0, {}), 0);
  const fs::path out = dir.path() / "out";
  pipeline::RunWriter writer(out);
  const pipeline::RunSummary summary = pipeline::run_sequence(dataset, *estimator, {}, writer);
  writer.finish(summary, {});
  const RunFiles files = read_run(out);

  // Every frame is logged; every readable one has a pose.
  ASSERT_EQ(files.log.size(), dataset.size());
  std::size_t unreadable = 0;
  for (const auto& [index, flag] : scenario.flagged) {
    unreadable += flag == "frame_error" ? 1 : 0;
  }
  EXPECT_EQ(summary.steps, dataset.size() - unreadable);
  EXPECT_EQ(files.trajectory.size(), summary.steps);

  // The log flags the broken frames, and only those have a frame_error or dropped frames.
  for (const auto& [index, flag] : scenario.flagged) {
    EXPECT_TRUE(has_flag(files.log[index], flag)) << index << " " << flag << "\n"
                                                  << files.log[index].dump();
  }
  for (std::size_t i = 0; i < files.log.size(); ++i) {
    const bool expected_error =
        std::count(scenario.flagged.begin(), scenario.flagged.end(),
                   std::pair<std::size_t, std::string>{i, "frame_error"}) > 0;
    EXPECT_EQ(files.log[i].contains("frame_error"), expected_error) << i;
    expect_no_null(files.log[i], "log.jsonl line " + std::to_string(i));
  }
  expect_no_null(files.summary, "summary.json");

  // Bounded error from the fault on (the poses are on the true timestamps).
  const double fault_time = dataset.timestamp(kFault);
  double worst_position = 0.0, worst_rotation = 0.0;
  for (const io::StampedPose& pose : files.trajectory) {
    if (pose.timestamp < fault_time - 1e-9) {
      continue;
    }
    const auto gt = std::find_if(truth.begin(), truth.end(), [&](const io::StampedPose& p) {
      return std::abs(p.timestamp - pose.timestamp) < 1e-9;
    });
    ASSERT_NE(gt, truth.end()) << pose.timestamp;
    worst_position = std::max(worst_position, (pose.T_world_cam.t - gt->T_world_cam.t).norm());
    worst_rotation = std::max(worst_rotation,
                              core::rotation_angle_between(pose.T_world_cam.q, gt->T_world_cam.q) *
                                  180.0 / std::numbers::pi);
  }
  RecordProperty("worst_position_error_m", std::to_string(worst_position));
  RecordProperty("worst_rotation_error_deg", std::to_string(worst_rotation));
  std::printf("%s: worst error from the fault on %.4f m, %.3f deg\n", scenario.name.c_str(),
              worst_position, worst_rotation);
  EXPECT_LT(worst_position, kMaxPositionErrorM);
  EXPECT_LT(worst_rotation, kMaxRotationErrorDeg);
}

INSTANTIATE_TEST_SUITE_P(Faults, SequenceFault, ::testing::ValuesIn(scenarios()), scenario_name);

}  // namespace
}  // namespace ekfslam::test
