#pragma once
// Image loading for the dataset readers: every failure (missing file, undecodable file,
// wrong size, wrong pixel type) becomes an InputError that names the file.

#include <filesystem>
#include <string>

#include <opencv2/core/mat.hpp>

namespace ekfslam::io {

/// The expected size of an image; 0 × 0 accepts any size.
struct ImageSize {
  int width = 0;
  int height = 0;
};

/// Size of the image in `path` (decodes it); InputError when it cannot be read.
ImageSize read_image_size(const std::filesystem::path& path, const std::string& listed_in);

/// An 8-bit grey, colour (BGR) or colour+alpha image, converted to CV_8UC1 grey.
cv::Mat load_grey8(const std::filesystem::path& path, ImageSize expected,
                   const std::string& listed_in);

/// A single-channel 8- or 16-bit image, returned as is (CV_8UC1 or CV_16UC1).
cv::Mat load_mono(const std::filesystem::path& path, ImageSize expected,
                  const std::string& listed_in);

/// A single-channel 16-bit image (CV_16UC1), e.g. a depth or range PNG.
cv::Mat load_mono16(const std::filesystem::path& path, ImageSize expected,
                    const std::string& listed_in);

/// CV_32FC1 metres from raw 16-bit values: value / scale, with 0 and 65535 → 0 (invalid).
cv::Mat raw16_to_metres(const cv::Mat& raw16, double scale);

/// OpenCV type name of a matrix, e.g. "8UC3", for messages.
std::string image_type_name(const cv::Mat& image);

}  // namespace ekfslam::io
