#include "ekfslam/io/tof_folder_dataset.hpp"

#include <utility>
#include <vector>

#include "ekfslam/core/error.hpp"
#include "ekfslam/io/camera_yaml.hpp"
#include "ekfslam/io/dataset_base.hpp"
#include "ekfslam/io/image_loading.hpp"
#include "ekfslam/io/tof_frame_list.hpp"

namespace ekfslam::io {

namespace fs = std::filesystem;

namespace {

class TofFolderDataset final : public DatasetBase {
 public:
  TofFolderDataset(DatasetInfo info, std::vector<TofFrameEntry> entries, double range_scale,
                   double confidence_scale)
      : DatasetBase(std::move(info)),
        entries_(std::move(entries)),
        range_scale_(range_scale),
        confidence_scale_(confidence_scale) {}

  Frame frame(std::size_t index) const override {
    Frame frame = empty_frame(index);
    const TofFrameEntry& entry = entries_[index];
    const ImageSize size{camera().width(), camera().height()};
    frame.intensity = load_mono(root() / entry.intensity, size, entry.listed_in);
    frame.range =
        raw16_to_metres(load_mono16(root() / entry.range, size, entry.listed_in), range_scale_);
    if (!entry.confidence.empty()) {
      const cv::Mat raw = load_mono16(root() / entry.confidence, size, entry.listed_in);
      raw.convertTo(frame.confidence, CV_32F, 1.0 / confidence_scale_);
      frame.confidence.setTo(0.0f, frame.range == 0.0f);  // 0 where the range is invalid
    }
    return frame;
  }

 private:
  std::vector<TofFrameEntry> entries_;
  double range_scale_;
  double confidence_scale_;
};

}  // namespace

std::unique_ptr<Dataset> open_tof_folder_dataset(const fs::path& root,
                                                 const DatasetOptions& options) {
  const fs::path list_file = root / "frames.txt";
  const fs::path yaml_file = root / "camera.yaml";
  std::error_code ec;
  if (!fs::is_regular_file(list_file, ec)) {
    throw InputError("'" + list_file.string() +
                     "' not found: a tof-folder dataset needs frames.txt and camera.yaml");
  }
  TofFrameList list = read_tof_frame_list(list_file);
  if (list.frames.empty()) {
    throw InputError("'" + list_file.string() + "' lists no frames");
  }
  if (!fs::is_regular_file(yaml_file, ec)) {
    throw InputError("'" + yaml_file.string() +
                     "' not found: a tof-folder dataset needs camera.yaml with the keys " +
                     camera_yaml_keys());
  }
  const CameraYaml yaml = read_camera_yaml(yaml_file);
  ImageSize size{yaml.width.value_or(0), yaml.height.value_or(0)};
  if (!yaml.width || !yaml.height) {
    const TofFrameEntry& first = list.frames.front();
    size = read_image_size(root / first.intensity, first.listed_in);
  }
  const camera::CameraIntrinsics intrinsics = intrinsics_from_yaml(yaml, size.width, size.height);

  DatasetInfo info{DatasetFormat::tof_folder,
                   root,
                   camera::PinholeCamera(intrinsics),
                   yaml.range_type.value_or(camera::RangeType::radial),
                   std::nullopt,
                   {},
                   "camera.yaml (" + yaml_file.string() + ")",
                   {}};
  const double range_scale = options.depth_scale.value_or(
      list.range_scale.value_or(yaml.depth_scale.value_or(kTofDefaultRangeScale)));
  const double confidence_scale = list.confidence_scale.value_or(kTofDefaultConfidenceScale);
  read_ground_truth_if_present(root, info);
  for (const TofFrameEntry& entry : list.frames) {
    info.timestamps.push_back(entry.timestamp);
  }
  return std::make_unique<TofFolderDataset>(std::move(info), std::move(list.frames), range_scale,
                                            confidence_scale);
}

}  // namespace ekfslam::io
