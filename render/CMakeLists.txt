file(GLOB render_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(NOT render_sources)  # the module has no code yet
  file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/empty.cpp "")
  set(render_sources ${CMAKE_CURRENT_BINARY_DIR}/empty.cpp)
endif()
add_library(render STATIC ${render_sources})
target_include_directories(render PUBLIC ${PROJECT_SOURCE_DIR})
# mesh: the Mesh hand-off type; render/ includes no surface/ header.
target_link_libraries(render PUBLIC mesh io Eigen3::Eigen TBB::tbb embree PNG::PNG PkgConfig::OSMESA)
