# The Python module `ekfslam` (pybind11) over the core's libraries: Slam, read_dataset,
# run_dataset, evaluate. Built into this folder (PYTHONPATH=build/python); tests in tests/python/.
pybind11_add_module(ekfslam_python MODULE
  module.cpp slam_bindings.cpp dataset_bindings.cpp eval_bindings.cpp run_bindings.cpp
  numpy_views.cpp)
set_target_properties(ekfslam_python PROPERTIES OUTPUT_NAME ekfslam
                      LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(ekfslam_python PRIVATE ekfslam::ekfslam ekfslam::eval ekfslam::io)
ekfslam_set_warnings(ekfslam_python)
