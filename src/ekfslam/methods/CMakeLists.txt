# Every method by name (`ekfslam run --method`): the core's estimators and, when they are
# built, the OpenCV baselines.
if(EKFSLAM_BUILD_BASELINES)
  set(baseline_sources baseline_estimator.cpp baseline_methods.cpp)
  set(baseline_deps ekfslam::baseline)
  set(headers methods.hpp baseline_methods.hpp baseline_estimator.hpp)
else()
  set(baseline_sources without_baselines.cpp)
  set(headers methods.hpp baseline_methods.hpp)
endif()
ekfslam_add_module(methods
  SOURCES methods.cpp ${baseline_sources}
  HEADERS ${headers}
  DEPS ekfslam::pipeline ${baseline_deps}
  COMPONENT tools)
