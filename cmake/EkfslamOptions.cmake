# What to build besides the core (the estimators vro, ekf, ekf-fr, their readers and config,
# the evaluation and the ekfslam::ekfslam facade), each OFF-able. A component that needs
# another one is forced OFF without it.

option(EKFSLAM_BUILD_TESTS "Build the unit tests" ON)
option(EKFSLAM_BUILD_BASELINES "Build the OpenCV-contrib rgbd odometry baselines (cv-*)" ON)
option(EKFSLAM_BUILD_SIM "Build the ToF simulator (Embree)" ON)
option(EKFSLAM_BUILD_LOOP "Build loop closure: submaps, the pose graph (Ceres)" ON)
cmake_dependent_option(EKFSLAM_BUILD_APPS
  "Build the ekfslam command line (CLI11) and its modules: report, viz (OpenCV videoio), benchmark"
  ON "EKFSLAM_BUILD_SIM" OFF)
cmake_dependent_option(EKFSLAM_BUILD_BENCH
  "Build the Google Benchmark micro-benchmarks (bench/)" ON "EKFSLAM_BUILD_APPS" OFF)

# The Python module (pybind11, numpy) is built by default when pybind11 is found, against
# Debian's interpreter. Not with the sanitizers: python itself is not instrumented, and
# preloading libasan into it is fragile.
set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python the module is built for")
if(NOT DEFINED EKFSLAM_BUILD_PYTHON)
  set(PYBIND11_FINDPYTHON ON)
  find_package(pybind11 2.6 CONFIG QUIET)
  set(python_default ${pybind11_FOUND})
  if(EKFSLAM_SANITIZE)
    set(python_default OFF)
  endif()
endif()
option(EKFSLAM_BUILD_PYTHON "Build the Python module (pybind11)" ${python_default})
if(EKFSLAM_BUILD_PYTHON AND EKFSLAM_SANITIZE)
  message(FATAL_ERROR "EKFSLAM_BUILD_PYTHON is not supported with EKFSLAM_SANITIZE")
endif()
