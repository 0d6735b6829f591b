#pragma once
// Run folders for the report tests: the estimators run over the simulated wall dataset and
// write what `ekfslam run --out` writes.

#include <filesystem>
#include <string>
#include <vector>

#include "ekfslam/io/dataset.hpp"
#include "ekfslam/pipeline/run_sequence.hpp"
#include "ekfslam/pipeline/run_writer.hpp"
#include "support/test_data.hpp"
#include "support/wall_dataset.hpp"

namespace ekfslam::test {

/// Runs `method` (seed 0, default configuration) over the dataset in `dataset_dir` and
/// writes its run folder `out`, naming the dataset and its ground truth in summary.json.
inline void write_run(const std::filesystem::path& dataset_dir, const std::string& method,
                      const std::filesystem::path& out) {
  const auto dataset = io::open_dataset(dataset_dir);
  const auto estimator =
      pipeline::make_estimator(method, {}, pipeline::initial_pose(*dataset, 0, {}), 0);
  pipeline::RunWriter writer(out);
  const pipeline::RunSummary summary = pipeline::run_sequence(*dataset, *estimator, {}, writer);
  nlohmann::json extra = pipeline::dataset_provenance(*dataset);
  extra["seed"] = 0;
  writer.finish(summary, extra);
}

/// A wall dataset of `frames` frames and the run folders of vro, ekf and ekf-fr on it, in
/// a scratch folder removed with the object.
class WallRuns {
 public:
  explicit WallRuns(int frames) : scratch_("report_wall") {
    write_wall_dataset(dataset(), frames);
    for (const char* method : {"vro", "ekf", "ekf-fr"}) {
      run_dirs_.push_back(scratch_.path() / "runs" / method);
      write_run(dataset(), method, run_dirs_.back());
    }
  }
  std::filesystem::path dataset() const { return scratch_.path() / "wall"; }
  const std::vector<std::filesystem::path>& run_dirs() const { return run_dirs_; }
  const std::filesystem::path& scratch() const { return scratch_.path(); }

 private:
  ScratchDir scratch_;
  std::vector<std::filesystem::path> run_dirs_;
};

}  // namespace ekfslam::test
