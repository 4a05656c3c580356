# Measures shared by the tests and `wcsph study`, so each figure is computed by one function.
file(GLOB validation_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(validation STATIC ${validation_sources})
target_include_directories(validation PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(validation PUBLIC sim mesh Eigen3::Eigen)
