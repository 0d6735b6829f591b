# The installed package as a downstream project sees it: install into a prefix under the
# build folder, build examples/ out of tree with find_package(ekfslam), run it on a few
# frames. Not with the sanitizers: the installed libraries would need the example to be
# built and run with them too.
if(NOT EKFSLAM_SANITIZE)
  add_test(NAME install_and_build_example
           COMMAND ${CMAKE_COMMAND}
             -DBUILD_DIR=${PROJECT_BINARY_DIR}
             -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
             -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/work
             -DDATA_DIR=${EKFSLAM_DATA_DIR}
             -DCXX_COMPILER=${CMAKE_CXX_COMPILER}
             -P ${CMAKE_CURRENT_SOURCE_DIR}/install_and_build_example.cmake)
  set_tests_properties(install_and_build_example PROPERTIES TIMEOUT 300)
endif()
