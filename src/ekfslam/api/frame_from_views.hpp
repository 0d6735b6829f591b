#pragma once
// Internal: an io::Frame from the caller's buffers, checked (Slam::process()).

#include "ekfslam/api/image_view.hpp"
#include "ekfslam/api/slam.hpp"
#include "ekfslam/io/frame.hpp"

namespace ekfslam::api {

/// The frame of `camera` at `timestamp` holding copies of the images (range in metres,
/// confidence as float). Throws InputError naming the input that is missing, of the wrong
/// size or of the wrong pixel format.
[[nodiscard]] io::Frame frame_from_views(const Camera& camera, const camera::PinholeCamera& model,
                                         double timestamp, const ImageView& intensity,
                                         const ImageView& range, const ImageView& confidence);

}  // namespace ekfslam::api
