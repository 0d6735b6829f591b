#pragma once
// One MESA SwissRanger ASCII .dat frame (docs/formats.md): blocks introduced by a line
// `% <name>`, each 144 rows × 176 tab-separated values ("nan" allowed):
//   % Calibrated Distance                   z [m]
//   % Calibrated xVector, % Calibrated yVector
//                                           x, y [m] in the sensor's frame, whose x and y
//                                           point opposite to the image's u and v
//   % Amplitude                             16-bit scale
//   % Confidence map                        the sensor's own scale
//   % additional data / time stamp [ms]     first value: time stamp [ms] (optional block)

#include <filesystem>
#include <optional>
#include <string_view>

#include <opencv2/core/mat.hpp>

namespace ekfslam::io {

inline constexpr int kSr4000Width = 176;
inline constexpr int kSr4000Height = 144;

struct Sr4000Frame {
  cv::Mat z;                           ///< CV_32FC1 "Calibrated Distance" as in the file [m]
  cv::Mat x;                           ///< CV_32FC1 "Calibrated xVector" as in the file [m]
  cv::Mat y;                           ///< CV_32FC1 "Calibrated yVector" as in the file [m]
  cv::Mat amplitude;                   ///< CV_32FC1 "Amplitude" as in the file
  cv::Mat confidence;                  ///< CV_32FC1 "Confidence map" as in the file
  std::optional<double> timestamp_ms;  ///< first value of the time-stamp block, if finite
};

/// Parses the text of a .dat frame whose blocks are `height` rows × `width` values; `file`
/// names it in messages. Throws InputError naming the file and the block (and line) for a
/// missing block, a wrong number of rows or values, or a value that is not a number.
Sr4000Frame parse_sr4000_dat(std::string_view text, const std::filesystem::path& file,
                             int width = kSr4000Width, int height = kSr4000Height);

/// parse_sr4000_dat() of a file; throws InputError naming it when it cannot be opened.
Sr4000Frame read_sr4000_dat(const std::filesystem::path& file, int width = kSr4000Width,
                            int height = kSr4000Height);

/// The time stamp [ms] in the text of a .dat file's end (the last "time stamp" block's
/// first value); std::nullopt when the block is absent or its first value is not finite.
std::optional<double> parse_sr4000_timestamp_ms(std::string_view tail);

/// Only the time stamp of a .dat file [ms], read from the end of the file without parsing
/// the images (see parse_sr4000_timestamp_ms).
std::optional<double> read_sr4000_timestamp_ms(const std::filesystem::path& file);

/// Whether a pixel is valid: x, y, z finite, z > 0 and amplitude > 0 (the SR4000 reports
/// amplitude 0 where it received no usable signal; such pixels have garbage z).
bool sr4000_pixel_valid(float x, float y, float z, float amplitude);

}  // namespace ekfslam::io
