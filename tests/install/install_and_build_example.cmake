# cmake -P: installs BUILD_DIR into WORK_DIR/prefix, checks that the installed package names
# no path of SOURCE_DIR or BUILD_DIR, configures and builds SOURCE_DIR/examples against it
# alone and runs it on 5 frames of DATA_DIR/7scenes_1000 (not run when that is absent).

function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "failed (${rc}): ${ARGN}\n${out}\n${err}")
  endif()
  set(output "${out}" PARENT_SCOPE)
endfunction()

file(REMOVE_RECURSE ${WORK_DIR})
set(prefix ${WORK_DIR}/prefix)
run(${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix})

file(GLOB_RECURSE package_files ${prefix}/lib/cmake/ekfslam/*.cmake)
foreach(file IN LISTS package_files)
  file(READ ${file} text)
  foreach(tree IN ITEMS ${SOURCE_DIR} ${BUILD_DIR})
    string(FIND "${text}" "${tree}" at)
    if(NOT at EQUAL -1)
      message(FATAL_ERROR "${file} names ${tree}")
    endif()
  endforeach()
endforeach()
foreach(header ekfslam/ekfslam.hpp ekfslam/version.hpp ekfslam/api/slam.hpp
               ekfslam/baseline/baseline_config.hpp ekfslam/io/dataset.hpp)
  if(NOT EXISTS ${prefix}/include/${header})
    message(FATAL_ERROR "${header} is not installed")
  endif()
endforeach()

run(${CMAKE_COMMAND} -S ${SOURCE_DIR}/examples -B ${WORK_DIR}/examples
    -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_COMPILER=${CXX_COMPILER}
    -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_FIND_PACKAGE_NO_PACKAGE_REGISTRY=ON)
file(READ ${WORK_DIR}/examples/CMakeCache.txt cache)
string(FIND "${cache}" "ekfslam_DIR:PATH=${prefix}/lib/cmake/ekfslam" at)
if(at EQUAL -1)
  message(FATAL_ERROR "the example did not find the installed ekfslam")
endif()
run(${CMAKE_COMMAND} --build ${WORK_DIR}/examples -j2)

set(dataset ${DATA_DIR}/7scenes_1000)
if(NOT IS_DIRECTORY ${dataset})
  message(STATUS "${dataset} is absent: the example was built but not run")
  return()
endif()
run(${WORK_DIR}/examples/run_dataset ${dataset} 5)
string(REGEX MATCHALL "\n[0-9]+\\.[0-9]+ [-0-9.]+ [-0-9.]+ [-0-9.]+ [0-9]+ " poses "\n${output}")
list(LENGTH poses count)
if(NOT count EQUAL 5 OR NOT output MATCHES "# 5 frames, 0 odometry failures")
  message(FATAL_ERROR "expected 5 poses and no failure, got:\n${output}")
endif()
message(STATUS "the installed example ran:\n${output}")
