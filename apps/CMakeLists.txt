add_executable(ekfslam
  ekfslam/main.cpp
  ekfslam/info_command.cpp
  ekfslam/config_command.cpp
  ekfslam/run_command.cpp
  ekfslam/eval_command.cpp
  ekfslam/simulate_command.cpp
  ekfslam/benchmark_command.cpp
  ekfslam/report_command.cpp
  ekfslam/plot_command.cpp
  ekfslam/consistency_command.cpp
  ekfslam/progress_line.cpp)
target_link_libraries(ekfslam PRIVATE ekfslam::benchmark ekfslam::config ekfslam::methods ekfslam::pipeline ekfslam::eval
  ekfslam::report ekfslam::sim ekfslam::viz ekfslam::io CLI11::CLI11)
ekfslam_set_warnings(ekfslam)
