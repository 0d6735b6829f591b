ekfslam_add_test(test_cli SOURCES test_cli.cpp test_cli_benchmark.cpp test_cli_errors.cpp
                          test_cli_progress.cpp test_cli_loop.cpp
                 DEPS ekfslam::sim ekfslam::io opencv_videoio util)
add_dependencies(test_cli ekfslam)
target_compile_definitions(test_cli PRIVATE EKFSLAM_BINARY="$<TARGET_FILE:ekfslam>"
                                            EKFSLAM_WITH_LOOP=$<BOOL:${EKFSLAM_BUILD_LOOP}>)
