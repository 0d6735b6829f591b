#pragma once
// The run files of ekf-fr-lc besides the common ones (docs/formats.md, docs/loop_closure.md):
//   trajectory_optimized.txt  every step in its latest keyframe, optimized (TUM)
//   loops.jsonl               one line per loop candidate examined
//   graph.g2o                 the pose graph after the last optimization (g2o_file.hpp)

#include <filesystem>
#include <nlohmann/json.hpp>

#include "ekfslam/loop/loop_closing_estimator.hpp"

namespace ekfslam::loop {

nlohmann::json to_json(const LoopCandidate& candidate);

/// Opens `dir`/loops.jsonl and hands the estimator a sink that writes each candidate to it as
/// it is examined (a line, flushed), so the candidates are not kept for the end of the run.
/// Throws InputError when the file cannot be opened, and from the step that fails to write.
void stream_loop_candidates(const std::filesystem::path& dir, LoopClosingEstimator& estimator);

/// Writes the three files into `dir` (loops.jsonl only when the candidates were not
/// streamed to it); returns the summary of the loop closure for
/// summary.json (keyframes and their bytes, candidates, accepted loops,
/// milliseconds).
nlohmann::json write_loop_outputs(const std::filesystem::path& dir,
                                  const LoopClosingEstimator& estimator);

}  // namespace ekfslam::loop
