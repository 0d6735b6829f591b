#pragma once
// A dataset whose frames are broken after loading, for the faults a file on disk cannot
// carry (a ToF folder stores NaN and negative range as 0): it forwards every call to the
// wrapped dataset and lets `fault` change each loaded frame.

#include <functional>
#include <memory>
#include <utility>

#include "ekfslam/io/dataset.hpp"

namespace ekfslam::test {

class FaultyDataset final : public io::Dataset {
 public:
  using Fault = std::function<void(std::size_t index, io::Frame& frame)>;

  FaultyDataset(std::unique_ptr<io::Dataset> dataset, Fault fault)
      : dataset_(std::move(dataset)), fault_(std::move(fault)) {}

  io::DatasetFormat format() const override { return dataset_->format(); }
  const std::filesystem::path& root() const override { return dataset_->root(); }
  std::size_t size() const override { return dataset_->size(); }
  double timestamp(std::size_t index) const override { return dataset_->timestamp(index); }
  io::Frame frame(std::size_t index) const override {
    io::Frame frame = dataset_->frame(index);
    fault_(index, frame);
    return frame;
  }
  const camera::PinholeCamera& camera() const override { return dataset_->camera(); }
  camera::RangeType range_type() const override { return dataset_->range_type(); }
  const std::optional<io::Trajectory>& ground_truth() const override {
    return dataset_->ground_truth();
  }
  const std::filesystem::path& ground_truth_file() const override {
    return dataset_->ground_truth_file();
  }
  std::string camera_source() const override { return dataset_->camera_source(); }

 private:
  std::unique_ptr<io::Dataset> dataset_;
  Fault fault_;
};

}  // namespace ekfslam::test
