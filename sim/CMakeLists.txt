file(GLOB sim_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(NOT sim_sources)  # the module has no code yet
  file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/empty.cpp "")
  set(sim_sources ${CMAKE_CURRENT_BINARY_DIR}/empty.cpp)
endif()
add_library(sim STATIC ${sim_sources})
target_include_directories(sim PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sim PUBLIC Eigen3::Eigen TBB::tbb)
# sqrt without the errno check (the solver never reads errno): lets the pair loops vectorise;
# results are unchanged (IEEE sqrt either way)
target_compile_options(sim PRIVATE -fno-math-errno)
# the vector instructions WCSPH_SIMD chose; no multiply-add contraction, so every choice gives the
# same bits
target_compile_options(sim PRIVATE -ffp-contract=off ${WCSPH_SIMD_FLAGS})
