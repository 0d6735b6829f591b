#pragma once
// The steps of ekf-fr-lc as its trajectories need them (docs/loop_closure.md, "Bounded
// memory"): each step's time, the graph node its latest keyframe is a pose on, its camera
// relative to that node and the filter's own pose. The records go to an unnamed temporary
// file (std::tmpfile: removed when closed, also when the process ends), so the memory does not
// grow with the run; where no temporary file can be made, they stay in memory.

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <deque>
#include <functional>
#include <memory>

#include "ekfslam/core/pose.hpp"

namespace ekfslam::loop {

struct StepRecord {
  static constexpr std::uint32_t no_node = 0xffffffffu;  ///< before the first keyframe
  double timestamp = 0.0;
  std::uint32_t node = no_node;  ///< the graph node of the step's latest keyframe
  core::Pose T_node_cam;         ///< the camera in that node's frame (the world's before it)
  core::Pose T_world_cam;        ///< online: the filter's pose, uncorrected
};

class StepLog {
 public:
  enum class Storage { temporary_file, memory };

  /// `temporary_file` falls back to memory when the file cannot be made (storage() tells).
  explicit StepLog(Storage storage = Storage::temporary_file);

  /// Throws InputError when the temporary file cannot be written.
  void push_back(const StepRecord& record);
  std::size_t size() const { return size_; }
  Storage storage() const { return file_ ? Storage::temporary_file : Storage::memory; }
  /// Calls `visit` with every record, in order. Throws InputError when the file cannot be read
  /// back. Not thread-safe (it moves the file's position and back).
  void for_each(const std::function<void(const StepRecord&)>& visit) const;

 private:
  struct CloseFile {
    void operator()(std::FILE* f) const { std::fclose(f); }
  };
  std::unique_ptr<std::FILE, CloseFile> file_;
  std::deque<StepRecord> memory_;
  std::size_t size_ = 0;
};

}  // namespace ekfslam::loop
