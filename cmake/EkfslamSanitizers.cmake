# Sanitizer builds (`make test-asan`, `make fuzz`): every target of the project is compiled
# and linked with AddressSanitizer + UndefinedBehaviorSanitizer. A UBSan finding aborts (no
# recovery), so the test that hits it fails. Third-party libraries (OpenCV, yaml-cpp, ...)
# are Debian's uninstrumented builds; ASan still checks every access our code makes.

option(EKFSLAM_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(EKFSLAM_FUZZ "Build the libFuzzer parser targets of fuzz/ (clang only; implies EKFSLAM_SANITIZE)"
       OFF)

if(EKFSLAM_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "EKFSLAM_FUZZ needs clang's libFuzzer: configure with "
                        "-DCMAKE_CXX_COMPILER=clang++ (or run `make fuzz`)")
  endif()
  set(EKFSLAM_SANITIZE ON)
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

if(EKFSLAM_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
  # GCC 12's flow analysis under -fsanitize reports -Wmaybe-uninitialized inside libstdc++
  # itself (std::regex's std::function states), which -Werror turns into a failed build; the
  # Release build keeps the warning.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    add_compile_options(-Wno-maybe-uninitialized)
  endif()
endif()
