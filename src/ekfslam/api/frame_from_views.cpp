#include "ekfslam/api/frame_from_views.hpp"

#include <opencv2/core.hpp>

#include <initializer_list>
#include <string>

#include "ekfslam/core/error.hpp"
#include "ekfslam/io/image_loading.hpp"

namespace ekfslam {
namespace {

struct FormatTraits {
  const char* name;
  int cv_type;
  std::size_t bytes;
};

FormatTraits traits(PixelFormat format) {
  switch (format) {
    case PixelFormat::u8:
      return {"u8", CV_8UC1, 1};
    case PixelFormat::u16:
      return {"u16", CV_16UC1, 2};
    case PixelFormat::f32:
      return {"f32", CV_32FC1, 4};
  }
  return {"?", -1, 0};
}

}  // namespace

std::size_t pixel_size(PixelFormat format) {
  return traits(format).bytes;
}

}  // namespace ekfslam

namespace ekfslam::api {
namespace {

// A copy of `view` after checking it is there, has the camera's size, one of the `allowed`
// formats and a stride that holds a row.
cv::Mat checked_copy(const char* name, const ImageView& view, const camera::PinholeCamera& model,
                     std::initializer_list<PixelFormat> allowed) {
  if (view.empty()) {
    throw InputError(std::string(name) + " image: no data");
  }
  if (view.width != model.width() || view.height != model.height()) {
    throw InputError(std::string(name) + " image is " + std::to_string(view.width) + "x" +
                     std::to_string(view.height) + ", the camera's " +
                     std::to_string(model.width()) + "x" + std::to_string(model.height()));
  }
  bool known = false;
  std::string names;
  for (const PixelFormat f : allowed) {
    known = known || f == view.format;
    names += (names.empty() ? "" : ", ") + std::string(traits(f).name);
  }
  if (!known) {
    throw InputError(std::string(name) + " image: pixel format " + traits(view.format).name +
                     " is not one of " + names);
  }
  const std::size_t row_bytes = static_cast<std::size_t>(view.width) * pixel_size(view.format);
  const std::size_t stride = view.stride_bytes == 0 ? row_bytes : view.stride_bytes;
  if (stride < row_bytes) {
    throw InputError(std::string(name) + " image: stride " + std::to_string(stride) +
                     " bytes is shorter than a row (" + std::to_string(row_bytes) + ")");
  }
  // cv::Mat does not write through a view it only reads from; clone() copies it out.
  return cv::Mat(view.height, view.width, traits(view.format).cv_type, const_cast<void*>(view.data),
                 stride)
      .clone();
}

}  // namespace

io::Frame frame_from_views(const Camera& camera, const camera::PinholeCamera& model,
                           double timestamp, const ImageView& intensity, const ImageView& range,
                           const ImageView& confidence) {
  io::Frame frame(model);
  frame.timestamp = timestamp;
  frame.range_type = camera.range_type;
  frame.intensity =
      checked_copy("intensity", intensity, model, {PixelFormat::u8, PixelFormat::u16});
  cv::Mat raw_range = checked_copy("range", range, model, {PixelFormat::f32, PixelFormat::u16});
  frame.range = range.format == PixelFormat::u16
                    ? io::raw16_to_metres(raw_range, camera.range_units_per_metre)
                    : raw_range;
  if (!confidence.empty()) {
    checked_copy("confidence", confidence, model,
                 {PixelFormat::u8, PixelFormat::u16, PixelFormat::f32})
        .convertTo(frame.confidence, CV_32FC1);
  }
  return frame;
}

}  // namespace ekfslam::api
