#pragma once
// Every parser of a file a user hands ekfslam, behind one function of raw bytes. The
// libFuzzer targets (fuzz_parser.cpp) and the corpus regression test
// (tests/fuzz/test_parser_corpus.cpp) both call these functions.
//
// Contract: a parser either accepts the bytes or throws ekfslam::InputError / ConfigError.
// Anything else is a bug: a crash, a sanitizer report, another exception, or a broken
// postcondition of the parsed value (thrown here as std::logic_error).

#include <string_view>
#include <vector>

namespace ekfslam::fuzz {

struct ParserTarget {
  const char* name;                       ///< the fuzz target's name and its corpus folder
  void (*parse)(std::string_view bytes);  ///< parses and checks the result
};

/// Every parser target: tum_trajectory, pose_covariance, tum_list, tum_associations, tof_frame_list,
/// sr4000_dat, camera_yaml, config_yaml.
const std::vector<ParserTarget>& parser_targets();

/// The target called `name`; throws std::invalid_argument for an unknown name.
const ParserTarget& parser_target(std::string_view name);

/// The size of the SR4000 frames the sr4000_dat target parses (the reader takes the size
/// as a parameter; small frames keep fuzzing inputs short).
inline constexpr int kFuzzSr4000Width = 4;
inline constexpr int kFuzzSr4000Height = 3;

}  // namespace ekfslam::fuzz
