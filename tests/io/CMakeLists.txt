# Every test_<name>.cpp here becomes its own GoogleTest executable, discovered by ctest.
file(GLOB test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
foreach(src ${test_sources})
  get_filename_component(name ${src} NAME_WE)
  add_executable(io_${name} ${src})
  target_link_libraries(io_${name} PRIVATE io GTest::gtest GTest::gtest_main)
  target_compile_definitions(io_${name} PRIVATE
                             WCSPH_TEST_WORK_DIR="${CMAKE_CURRENT_BINARY_DIR}/work")
  gtest_discover_tests(io_${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS io)
endforeach()
