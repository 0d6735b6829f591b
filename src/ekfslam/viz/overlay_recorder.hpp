#pragma once
// Records the overlay of every step of a run (viz/overlay.hpp) into a video and/or a folder
// of PNGs, as a pipeline::RunObserver.
//
// Video: Debian 12's OpenCV 4.6 writes MP4 through FFmpeg; checked here, both fourcc mp4v
// (MPEG-4 Part 2) and avc1 (H.264 by libx264) write files that cv::VideoCapture reads back
// frame for frame. `.mp4` uses mp4v by default: measured on 100 overlays of 1120×480 it takes
// ~3 ms of CPU a frame, avc1 ~34 ms (files ~2.5× smaller, and the one browsers play), which
// on a 2-core machine slows the run itself down. The other is tried when the requested one
// cannot open. `.avi` uses MJPG.

#include <opencv2/videoio.hpp>

#include <cstddef>
#include <filesystem>
#include <string>

#include "ekfslam/pipeline/run_sequence.hpp"
#include "ekfslam/viz/overlay.hpp"

namespace ekfslam::viz {

struct RecorderOutputs {
  std::filesystem::path video;     ///< .mp4 or .avi; empty = no video
  std::filesystem::path png_dir;   ///< frame_NNNNNN.png per step; empty = no PNGs
  double fps = 10.0;               ///< frames per second of the video
  std::string mp4_codec = "mp4v";  ///< fourcc of a .mp4: mp4v or avc1
};

class OverlayRecorder : public pipeline::RunObserver {
 public:
  /// Creates the PNG folder. Throws InputError when it cannot be created or the video's
  /// extension is not .mp4 or .avi, ConfigError for fps ≤ 0, an unknown mp4 codec or an
  /// invalid overlay config.
  OverlayRecorder(RecorderOutputs outputs, const OverlayConfig& config);

  /// Renders and writes the step. The video is opened at the first frame (its size is the
  /// overlay's); throws InputError when it cannot be opened or a PNG cannot be written.
  void on_frame(std::size_t frame_index, const io::Frame& frame,
                const pipeline::StepResult& step) override;
  void on_step(std::size_t, const pipeline::StepResult&) override {}
  void on_frame_error(std::size_t, double, const std::string&) override {}

  /// Closes the video (also done by the destructor).
  void finish();

  std::size_t frames_written() const { return frames_; }
  /// The fourcc the video was opened with ("avc1", "mp4v", "MJPG"; empty before).
  const std::string& codec() const { return codec_; }
  /// Mean milliseconds per frame spent rendering and writing.
  double ms_per_frame() const { return frames_ > 0 ? total_ms_ / frames_ : 0.0; }

 private:
  void open_video(const cv::Size& size);

  RecorderOutputs outputs_;
  OverlayConfig config_;
  RunTrack track_;
  cv::VideoWriter video_;
  cv::Size size_;
  std::string codec_;
  std::size_t frames_ = 0;
  double total_ms_ = 0.0;
};

}  // namespace ekfslam::viz
