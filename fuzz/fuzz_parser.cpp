// One libFuzzer target per parser: built once per name in fuzz/corpus/ with
// EKFSLAM_FUZZ_TARGET set to it (fuzz/CMakeLists.txt). The expected errors are swallowed;
// any other exception escapes and libFuzzer reports it as a crash with its input.

#include <cstddef>
#include <cstdint>
#include <string_view>

#include "ekfslam/core/error.hpp"
#include "fuzz/parser_inputs.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const ekfslam::fuzz::ParserTarget& target =
      ekfslam::fuzz::parser_target(EKFSLAM_FUZZ_TARGET);
  try {
    target.parse(std::string_view(reinterpret_cast<const char*>(data), size));
  } catch (const ekfslam::InputError&) {
  } catch (const ekfslam::ConfigError&) {
  }
  return 0;
}
