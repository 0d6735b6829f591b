find_package(benchmark REQUIRED)
add_executable(bench_core bench_core.cpp)
target_link_libraries(bench_core PRIVATE ekfslam::camera ekfslam::core benchmark::benchmark)
ekfslam_set_warnings(bench_core)

add_executable(bench_vro bench_vro.cpp)
target_link_libraries(bench_vro PRIVATE ekfslam::frontend ekfslam::sim ekfslam::io benchmark::benchmark)
target_compile_definitions(bench_vro PRIVATE EKFSLAM_DEFAULT_DATA_DIR="${EKFSLAM_DATA_DIR}")
ekfslam_set_warnings(bench_vro)

add_executable(bench_viz bench_viz.cpp)
target_link_libraries(bench_viz PRIVATE ekfslam::viz ekfslam::pipeline ekfslam::sim ekfslam::io
  opencv_videoio benchmark::benchmark)
target_compile_definitions(bench_viz PRIVATE EKFSLAM_DEFAULT_DATA_DIR="${EKFSLAM_DATA_DIR}")
ekfslam_set_warnings(bench_viz)

add_executable(bench_sim bench_sim.cpp)
target_link_libraries(bench_sim PRIVATE ekfslam::sim benchmark::benchmark)
ekfslam_set_warnings(bench_sim)

add_executable(bench_estimators bench_estimators.cpp)
target_link_libraries(bench_estimators PRIVATE ekfslam::config ekfslam::pipeline ekfslam::sim ekfslam::io
  benchmark::benchmark)
target_compile_definitions(bench_estimators PRIVATE EKFSLAM_DEFAULT_DATA_DIR="${EKFSLAM_DATA_DIR}")
ekfslam_set_warnings(bench_estimators)

add_executable(long_run long_run.cpp)
target_link_libraries(long_run PRIVATE ekfslam::config ekfslam::methods ekfslam::sim CLI11::CLI11)
ekfslam_set_warnings(long_run)

add_executable(bench_loop bench_loop.cpp)
target_link_libraries(bench_loop PRIVATE ekfslam::loop benchmark::benchmark)
ekfslam_set_warnings(bench_loop)
