# The Python module's tests: pytest under the interpreter the module is built for, with the
# built module first on PYTHONPATH. Exit code 5 (no test collected) fails like any other.
execute_process(COMMAND ${Python_EXECUTABLE} -c "import pytest, numpy"
                RESULT_VARIABLE no_pytest OUTPUT_QUIET ERROR_QUIET)
if(no_pytest)
  message(STATUS "${Python_EXECUTABLE} has no pytest or numpy: the Python tests are not "
                 "registered (scripts/install-deps.sh --test installs them)")
  return()
endif()
add_test(NAME python_module
         COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(python_module PROPERTIES
  ENVIRONMENT "PYTHONPATH=$<TARGET_FILE_DIR:ekfslam_python>;EKFSLAM_DATA_DIR=${EKFSLAM_DATA_DIR};EKFSLAM_SOURCE_DIR=${PROJECT_SOURCE_DIR};PYTHONDONTWRITEBYTECODE=1")
