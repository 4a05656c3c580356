# The Mesh hand-off type (header only): surface/ produces it, render/ and scenes/ consume it.
add_library(mesh INTERFACE)
target_include_directories(mesh INTERFACE ${PROJECT_SOURCE_DIR})
target_link_libraries(mesh INTERFACE Eigen3::Eigen)
