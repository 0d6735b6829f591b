#include "ekfslam/io/image_loading.hpp"

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cstdint>

#include "ekfslam/core/error.hpp"

namespace ekfslam::io {

namespace {

std::string where(const std::filesystem::path& path, const std::string& listed_in) {
  return "image '" + path.string() + "'" +
         (listed_in.empty() ? "" : " (listed in " + listed_in + ")");
}

cv::Mat decode(const std::filesystem::path& path, const std::string& listed_in) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw InputError(where(path, listed_in) +
                     " does not exist: restore the file or remove its line from the list");
  }
  cv::Mat image;
  try {
    image = cv::imread(path.string(), cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception&) {
    image.release();
  }
  if (image.empty()) {
    throw InputError(where(path, listed_in) +
                     " cannot be decoded: it is corrupt or not an image (PNG/JPEG expected)");
  }
  return image;
}

void check_size(const cv::Mat& image, const std::filesystem::path& path, ImageSize expected,
                const std::string& listed_in) {
  if (expected.width > 0 && (image.cols != expected.width || image.rows != expected.height)) {
    throw InputError(where(path, listed_in) + " is " + std::to_string(image.cols) + "x" +
                     std::to_string(image.rows) + ", expected " + std::to_string(expected.width) +
                     "x" + std::to_string(expected.height) +
                     " (the camera model's size; check camera.yaml width/height)");
  }
}

}  // namespace

std::string image_type_name(const cv::Mat& image) {
  static constexpr const char* kDepths[] = {"8U", "8S", "16U", "16S", "32S", "32F", "64F", "16F"};
  return std::string(kDepths[image.depth()]) + "C" + std::to_string(image.channels());
}

ImageSize read_image_size(const std::filesystem::path& path, const std::string& listed_in) {
  const cv::Mat image = decode(path, listed_in);
  return ImageSize{image.cols, image.rows};
}

cv::Mat load_grey8(const std::filesystem::path& path, ImageSize expected,
                   const std::string& listed_in) {
  cv::Mat image = decode(path, listed_in);
  if (image.depth() != CV_8U || image.channels() == 2 || image.channels() > 4) {
    throw InputError(where(path, listed_in) + " has pixel type " + image_type_name(image) +
                     ", expected an 8-bit grey or colour image");
  }
  check_size(image, path, expected, listed_in);
  if (image.channels() == 3) {
    cv::cvtColor(image, image, cv::COLOR_BGR2GRAY);
  } else if (image.channels() == 4) {
    cv::cvtColor(image, image, cv::COLOR_BGRA2GRAY);
  }
  return image;
}

cv::Mat load_mono(const std::filesystem::path& path, ImageSize expected,
                  const std::string& listed_in) {
  cv::Mat image = decode(path, listed_in);
  if (image.type() != CV_8UC1 && image.type() != CV_16UC1) {
    throw InputError(where(path, listed_in) + " has pixel type " + image_type_name(image) +
                     ", expected a single-channel 8- or 16-bit PNG");
  }
  check_size(image, path, expected, listed_in);
  return image;
}

cv::Mat load_mono16(const std::filesystem::path& path, ImageSize expected,
                    const std::string& listed_in) {
  cv::Mat image = decode(path, listed_in);
  if (image.type() != CV_16UC1) {
    throw InputError(where(path, listed_in) + " has pixel type " + image_type_name(image) +
                     ", expected a single-channel 16-bit PNG");
  }
  check_size(image, path, expected, listed_in);
  return image;
}

cv::Mat raw16_to_metres(const cv::Mat& raw16, double scale) {
  cv::Mat metres(raw16.size(), CV_32FC1);
  for (int r = 0; r < raw16.rows; ++r) {
    const auto* in = raw16.ptr<std::uint16_t>(r);
    auto* out = metres.ptr<float>(r);
    for (int c = 0; c < raw16.cols; ++c) {
      const std::uint16_t v = in[c];
      out[c] = (v == 0 || v == 65535) ? 0.0f : static_cast<float>(v / scale);
    }
  }
  return metres;
}

}  // namespace ekfslam::io
