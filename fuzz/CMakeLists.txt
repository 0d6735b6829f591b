# The parsers behind raw bytes (parser_inputs.hpp), shared by the libFuzzer targets and the
# corpus regression test in tests/fuzz/, so it is built by every compiler.
add_library(ekfslam_parser_inputs STATIC parser_inputs.cpp)
target_include_directories(ekfslam_parser_inputs PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(ekfslam_parser_inputs PUBLIC ekfslam::io ekfslam::config)
ekfslam_set_warnings(ekfslam_parser_inputs)

# One fuzz target per corpus folder (fuzz/corpus/<name>/): fuzz_<name>.
if(EKFSLAM_FUZZ)
  file(GLOB corpus_dirs LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/corpus/*)
  set(fuzzers)
  foreach(dir IN LISTS corpus_dirs)
    get_filename_component(name ${dir} NAME)
    add_executable(fuzz_${name} fuzz_parser.cpp)
    target_compile_definitions(fuzz_${name} PRIVATE EKFSLAM_FUZZ_TARGET="${name}")
    target_link_libraries(fuzz_${name} PRIVATE ekfslam_parser_inputs)
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
    ekfslam_set_warnings(fuzz_${name})
    list(APPEND fuzzers fuzz_${name})
  endforeach()
  add_custom_target(fuzzers DEPENDS ${fuzzers})
endif()
