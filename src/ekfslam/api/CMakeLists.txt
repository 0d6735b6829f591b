# The public facade (docs/library.md): ekfslam::Slam over the core's estimators, installed as
# ekfslam::ekfslam with the umbrella header ekfslam/ekfslam.hpp and ekfslam/version.hpp.
configure_file(version.hpp.in ${PROJECT_BINARY_DIR}/include/ekfslam/version.hpp @ONLY)
ekfslam_add_module(api
  SOURCES slam.cpp frame_from_views.cpp result_from_step.cpp
  HEADERS slam.hpp image_view.hpp result.hpp
  DEPS ekfslam::pipeline ekfslam::config ekfslam::io ekfslam::core opencv_core
  EXPORT_NAME ekfslam)
target_include_directories(ekfslam_api PUBLIC $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>)
install(FILES ${PROJECT_SOURCE_DIR}/src/ekfslam/ekfslam.hpp
              ${PROJECT_BINARY_DIR}/include/ekfslam/version.hpp
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/ekfslam)
