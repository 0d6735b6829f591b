#include "ekfslam/io/tum_dataset.hpp"

#include <utility>
#include <vector>

#include "ekfslam/core/error.hpp"
#include "ekfslam/io/camera_yaml.hpp"
#include "ekfslam/io/dataset_base.hpp"
#include "ekfslam/io/image_loading.hpp"
#include "ekfslam/io/text_fields.hpp"
#include "ekfslam/io/tum_lists.hpp"

namespace ekfslam::io {

namespace fs = std::filesystem;

namespace {

class TumDataset final : public DatasetBase {
 public:
  TumDataset(DatasetInfo info, std::vector<ImagePair> pairs, double depth_scale)
      : DatasetBase(std::move(info)), pairs_(std::move(pairs)), depth_scale_(depth_scale) {}

  Frame frame(std::size_t index) const override {
    Frame frame = empty_frame(index);
    const ImagePair& pair = pairs_[index];
    const ImageSize size{camera().width(), camera().height()};
    frame.intensity = load_grey8(root() / pair.colour.path, size, pair.colour.listed_in);
    const cv::Mat raw = load_mono16(root() / pair.depth.path, size, pair.depth.listed_in);
    frame.range = raw16_to_metres(raw, depth_scale_);
    return frame;
  }

 private:
  std::vector<ImagePair> pairs_;
  double depth_scale_;
};

camera::CameraIntrinsics make_intrinsics(double fx, double fy, double cx, double cy,
                                         const double (&d)[5]) {
  camera::CameraIntrinsics intrinsics;
  intrinsics.width = 640;
  intrinsics.height = 480;
  intrinsics.fx = fx;
  intrinsics.fy = fy;
  intrinsics.cx = cx;
  intrinsics.cy = cy;
  intrinsics.k1 = d[0];
  intrinsics.k2 = d[1];
  intrinsics.p1 = d[2];
  intrinsics.p2 = d[3];
  intrinsics.k3 = d[4];
  return intrinsics;
}

}  // namespace

std::vector<ImagePair> read_tum_pairs(const fs::path& root) {
  std::error_code ec;
  for (const char* name : {"rgb.txt", "depth.txt"}) {
    if (!fs::is_regular_file(root / name, ec)) {
      throw InputError("'" + (root / name).string() +
                       "' not found: a tum dataset needs rgb.txt and depth.txt "
                       "(`timestamp path` per line)");
    }
  }
  const std::vector<ListEntry> colour = read_tum_list(root / "rgb.txt");
  const std::vector<ListEntry> depth = read_tum_list(root / "depth.txt");
  std::vector<ImagePair> pairs;
  if (fs::is_regular_file(root / "associations.txt", ec)) {
    pairs = read_associations(root / "associations.txt", colour, depth);
  } else {
    pairs = associate_by_timestamp(colour, depth, kTumMaxTimeDifference);
  }
  if (pairs.empty()) {
    throw InputError("'" + root.string() + "' has no frames: rgb.txt and depth.txt list " +
                     std::to_string(colour.size()) + " and " + std::to_string(depth.size()) +
                     " images, and none pair up within " + format_double(kTumMaxTimeDifference) +
                     " s (or associations.txt is empty)");
  }
  return pairs;
}

std::optional<PublishedIntrinsics> tum_published_intrinsics(const std::string& folder_name) {
  // https://cvg.cit.tum.de/data/datasets/rgbd-dataset/file_formats (colour camera, ROS
  // default distortion order d0..d4 = k1 k2 p1 p2 k3).
  if (folder_name.find("freiburg1") != std::string::npos) {
    return PublishedIntrinsics{
        "freiburg1",
        make_intrinsics(517.3, 516.5, 318.6, 255.3, {0.2624, -0.9531, -0.0054, 0.0026, 1.1633})};
  }
  if (folder_name.find("freiburg2") != std::string::npos) {
    return PublishedIntrinsics{
        "freiburg2",
        make_intrinsics(520.9, 521.0, 325.1, 249.7, {0.2312, -0.7849, -0.0033, -0.0001, 0.9172})};
  }
  if (folder_name.find("freiburg3") != std::string::npos) {
    return PublishedIntrinsics{"freiburg3",
                               make_intrinsics(535.4, 539.2, 320.1, 247.6, {0, 0, 0, 0, 0})};
  }
  return std::nullopt;
}

std::unique_ptr<Dataset> open_tum_dataset(const fs::path& root, const DatasetOptions& options) {
  std::vector<ImagePair> pairs = read_tum_pairs(root);
  const std::optional<CameraYaml> yaml = read_camera_yaml_if_present(root / "camera.yaml");
  std::error_code ec;
  const fs::path canonical = fs::weakly_canonical(root, ec);
  const std::string folder_name = (ec ? root : canonical).filename().string();

  std::optional<camera::CameraIntrinsics> intrinsics;
  std::string camera_source;
  if (yaml && yaml->has_intrinsics()) {
    ImageSize size{yaml->width.value_or(0), yaml->height.value_or(0)};
    if (!yaml->width || !yaml->height) {
      size = read_image_size(root / pairs.front().colour.path, pairs.front().colour.listed_in);
    }
    intrinsics = intrinsics_from_yaml(*yaml, size.width, size.height);
    camera_source = "camera.yaml (" + yaml->path.string() + ")";
  } else if (const auto published = tum_published_intrinsics(folder_name)) {
    intrinsics = published->intrinsics;
    camera_source =
        "published TUM " + published->name + " intrinsics (folder name '" + folder_name + "')";
  } else {
    throw InputError("no camera model for '" + root.string() + "': add '" +
                     (root / "camera.yaml").string() + "' with the keys " + camera_yaml_keys() +
                     " (only a folder named after freiburg1/2/3 has published defaults)");
  }

  DatasetInfo info{DatasetFormat::tum,
                   root,
                   camera::PinholeCamera(*intrinsics),
                   camera::RangeType::z_depth,
                   std::nullopt,
                   {},
                   camera_source,
                   {}};
  double depth_scale = kTumDepthScale;
  if (yaml) {
    depth_scale = yaml->depth_scale.value_or(depth_scale);
    info.range_type = yaml->range_type.value_or(info.range_type);
  }
  depth_scale = options.depth_scale.value_or(depth_scale);
  read_ground_truth_if_present(root, info);
  info.timestamps.reserve(pairs.size());
  for (const ImagePair& pair : pairs) {
    info.timestamps.push_back(pair.colour.timestamp);
  }
  return std::make_unique<TumDataset>(std::move(info), std::move(pairs), depth_scale);
}

}  // namespace ekfslam::io
