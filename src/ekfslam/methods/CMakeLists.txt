# Every method by name (`ekfslam run --method`): the core's estimators and, when they are
# built, the OpenCV baselines and loop closure (ekf-fr-lc).
if(EKFSLAM_BUILD_BASELINES)
  set(baseline_sources baseline_estimator.cpp baseline_methods.cpp)
  set(baseline_deps ekfslam::baseline)
  set(headers methods.hpp baseline_methods.hpp baseline_estimator.hpp)
else()
  set(baseline_sources without_baselines.cpp)
  set(headers methods.hpp baseline_methods.hpp)
endif()
if(EKFSLAM_BUILD_LOOP)
  set(loop_sources loop_methods.cpp)
  set(loop_deps ekfslam::loop)
else()
  set(loop_sources without_loop.cpp)
endif()
list(APPEND headers loop_methods.hpp)
ekfslam_add_module(methods
  SOURCES methods.cpp ${baseline_sources} ${loop_sources}
  HEADERS ${headers}
  DEPS ekfslam::pipeline ${baseline_deps} ${loop_deps}
  COMPONENT tools)
