include(GoogleTest)
set(WCSPH_TEST_DATA_DIR ${CMAKE_CURRENT_SOURCE_DIR}/data)
set(WCSPH_SOURCE_DIR ${PROJECT_SOURCE_DIR})

# One folder of tests per module; each owns its CMakeLists.txt.
foreach(module sim io surface validation render scenes)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()

# Benchmarks: built, not run by ctest.
add_subdirectory(bench)

# libFuzzer targets: only with clang, configured by .ci/fuzz.sh.
option(WCSPH_FUZZ "Build the libFuzzer targets in tests/fuzz (clang)" OFF)
if(WCSPH_FUZZ)
  add_subdirectory(fuzz)
endif()
