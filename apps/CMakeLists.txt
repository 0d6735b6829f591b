add_executable(ekfslam
  ekfslam/main.cpp
  ekfslam/info_command.cpp
  ekfslam/config_command.cpp
  ekfslam/run_command.cpp
  ekfslam/eval_command.cpp
  ekfslam/simulate_command.cpp)
target_link_libraries(ekfslam PRIVATE ekfslam::config ekfslam::pipeline ekfslam::eval ekfslam::sim ekfslam::io CLI11::CLI11)
ekfslam_set_warnings(ekfslam)

# A small generated dataset so that `make demo` has data on a fresh machine.
add_executable(ekfslam-sample-dataset sample_dataset.cpp)
target_link_libraries(ekfslam-sample-dataset PRIVATE ekfslam::sim ekfslam::io CLI11::CLI11)
ekfslam_set_warnings(ekfslam-sample-dataset)

set(EKFSLAM_SAMPLE_DATASET ${CMAKE_BINARY_DIR}/demo/sample)
add_custom_command(
  OUTPUT ${EKFSLAM_SAMPLE_DATASET}/frames.txt
  COMMAND ${CMAKE_COMMAND} -E rm -rf ${EKFSLAM_SAMPLE_DATASET}
  COMMAND ekfslam-sample-dataset ${EKFSLAM_SAMPLE_DATASET} --frames 60 --seed 0
  DEPENDS ekfslam-sample-dataset
  COMMENT "Generating the sample dataset in ${EKFSLAM_SAMPLE_DATASET}")
add_custom_target(sample_dataset ALL DEPENDS ${EKFSLAM_SAMPLE_DATASET}/frames.txt)
