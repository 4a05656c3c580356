# Every test_<name>.cpp here becomes its own GoogleTest executable, discovered by ctest.
file(GLOB test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
foreach(src ${test_sources})
  get_filename_component(name ${src} NAME_WE)
  add_executable(validation_${name} ${src})
  target_link_libraries(validation_${name} PRIVATE validation GTest::gtest GTest::gtest_main)
  target_compile_definitions(validation_${name} PRIVATE
                             WCSPH_TEST_DATA_DIR="${WCSPH_TEST_DATA_DIR}")
  gtest_discover_tests(validation_${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS measures)
endforeach()
