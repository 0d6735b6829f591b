#pragma once
// Derived TUM sequences for stress tests: every N-th frame of a recorded TUM folder (a lower
// frame rate, larger motion between frames), optionally with its colour images degraded
// (less contrast, blur). The new folder holds rgb.txt, depth.txt, associations.txt,
// groundtruth.txt (the source's poses over the frames' time span) and camera.yaml (copied);
// its lists name the source's images by absolute path, except the degraded colour images,
// which are written into its own rgb/ as PNG (lossless).

#include <cstddef>
#include <filesystem>
#include <optional>

namespace ekfslam::io {

struct TumSubsequenceOptions {
  std::size_t step = 1;                   ///< keep frames 0, step, 2·step, … of the source
  std::optional<std::size_t> max_frames;  ///< at most this many of them
  /// Colour images: I ↦ m + contrast · (I − m) per channel, m the image's mean (1: as is).
  double contrast = 1.0;
  double blur_sigma_px = 0.0;  ///< then a Gaussian blur of this σ [px] (0: none)

  bool degrades_images() const { return contrast != 1.0 || blur_sigma_px > 0.0; }
};

struct TumSubsequence {
  std::size_t frames = 0;          ///< frames listed
  std::size_t images_written = 0;  ///< degraded colour images written
};

/// Writes the subsequence of the TUM folder `source` into `out_dir` (created; it must not
/// hold a dataset already). Throws ConfigError for step 0, max_frames 0, contrast outside
/// (0, 1] or a negative or non-finite blur; InputError when `source` cannot be read as a TUM
/// folder or `out_dir` cannot be written.
[[nodiscard]] TumSubsequence write_tum_subsequence(const std::filesystem::path& source,
                                                   const std::filesystem::path& out_dir,
                                                   const TumSubsequenceOptions& options);

}  // namespace ekfslam::io
