#include "ekfslam/viz/overlay_recorder.hpp"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <array>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

#include "ekfslam/core/error.hpp"
#include "ekfslam/core/stopwatch.hpp"
#include "ekfslam/io/output_folder.hpp"

namespace ekfslam::viz {
namespace {

int fourcc(const std::string& name) {
  return cv::VideoWriter::fourcc(name[0], name[1], name[2], name[3]);
}

/// The fourccs to try for a file, the requested one first.
std::vector<std::string> codecs_for(const std::filesystem::path& video,
                                    const std::string& mp4_codec) {
  const std::string ext = video.extension().string();
  if (ext == ".mp4") {
    if (mp4_codec != "mp4v" && mp4_codec != "avc1") {
      throw ConfigError("video codec '" + mp4_codec + "': must be mp4v or avc1");
    }
    return {mp4_codec, mp4_codec == "mp4v" ? "avc1" : "mp4v"};
  }
  if (ext == ".avi") {
    return {"MJPG"};
  }
  throw InputError("--video " + video.string() + ": the file must end in .mp4 or .avi");
}

}  // namespace

OverlayRecorder::OverlayRecorder(RecorderOutputs outputs, const OverlayConfig& config)
    : outputs_(std::move(outputs)), config_(config) {
  validate(config_);
  require_config(outputs_.fps > 0.0 && outputs_.fps <= 1000.0, "video fps", "in (0, 1000]",
                 outputs_.fps);
  if (!outputs_.video.empty()) {
    codecs_for(outputs_.video, outputs_.mp4_codec);  // checked before the run starts
  }
  if (!outputs_.png_dir.empty()) {
    io::create_output_folder(outputs_.png_dir, "the PNG folder",
                             "give --frames-png a folder you can write");
  }
}

void OverlayRecorder::open_video(const cv::Size& size) {
  for (const std::string& codec : codecs_for(outputs_.video, outputs_.mp4_codec)) {
    if (video_.open(outputs_.video.string(), cv::CAP_FFMPEG, fourcc(codec), outputs_.fps, size)) {
      codec_ = codec;
      size_ = size;
      return;
    }
  }
  throw InputError("cannot open the video " + outputs_.video.string() +
                   " for writing (OpenCV's FFmpeg backend)");
}

void OverlayRecorder::on_frame(std::size_t frame_index, const io::Frame& frame,
                               const pipeline::StepResult& step) {
  const core::TimePoint start = core::now();
  track_.add(step);
  cv::Mat canvas = render_overlay(frame_index, step, frame, track_, config_);
  if (!outputs_.video.empty()) {
    if (!video_.isOpened()) {
      open_video(canvas.size());
    }
    if (canvas.size() != size_) {  // a camera of another size mid-run: keep the video's
      cv::resize(cv::Mat(canvas), canvas, size_, 0.0, 0.0, cv::INTER_AREA);
    }
    video_.write(canvas);
  }
  if (!outputs_.png_dir.empty()) {
    std::array<char, 32> name{};
    std::snprintf(name.data(), name.size(), "frame_%06zu.png", frame_index);
    const std::filesystem::path path = outputs_.png_dir / name.data();
    if (!cv::imwrite(path.string(), canvas)) {
      throw InputError("cannot write " + path.string());
    }
  }
  ++frames_;
  total_ms_ += core::ms_since(start);
}

void OverlayRecorder::finish() {
  video_.release();
}

}  // namespace ekfslam::viz
