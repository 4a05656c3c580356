# File primitives shared by render/ and scenes/ (no dependency on either).
file(GLOB io_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(io STATIC ${io_sources})
target_include_directories(io PUBLIC ${PROJECT_SOURCE_DIR})
