#pragma once
// A view of an image in the caller's own buffer (a driver's frame, a ROS message, a numpy
// array): ekfslam copies what it needs during Slam::process() and keeps no pointer.

#include <cstddef>

namespace ekfslam {

enum class PixelFormat {
  u8,   ///< unsigned 8-bit
  u16,  ///< unsigned 16-bit, native byte order
  f32,  ///< 32-bit float
};

/// Bytes per pixel of a format.
[[nodiscard]] std::size_t pixel_size(PixelFormat format);

/// One single-channel image, row-major, rows `stride_bytes` apart.
struct ImageView {
  const void* data = nullptr;  ///< nullptr: no image (an optional input left out)
  int width = 0;               ///< pixels
  int height = 0;              ///< pixels
  PixelFormat format = PixelFormat::u8;
  std::size_t stride_bytes = 0;  ///< bytes from one row to the next; 0: width · pixel size

  [[nodiscard]] bool empty() const { return data == nullptr; }
};

}  // namespace ekfslam
