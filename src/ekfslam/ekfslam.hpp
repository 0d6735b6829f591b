#pragma once
// ekfslam's public promise for a program that links ekfslam::ekfslam: this header (Slam,
// SlamConfig, Camera, ImageView, Result) and the version. docs/library.md lists the other
// installed headers (readers, config, evaluation) and what is internal.

#include "ekfslam/api/image_view.hpp"
#include "ekfslam/api/result.hpp"
#include "ekfslam/api/slam.hpp"
#include "ekfslam/version.hpp"
