# Scene, pipeline and CLI tests: all `unit` (each under ~16 s). Prefixed with the file name, so
# `ctest -R snapshot` picks the snapshot tests.
wcsph_module_tests(scenes LIBRARIES wcsph_scenes FILE_PREFIX)
# They run the wcsph executable too.
file(GLOB test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
foreach(src ${test_sources})
  get_filename_component(name ${src} NAME_WE)
  add_dependencies(scenes_${name} wcsph)
  target_compile_definitions(scenes_${name} PRIVATE WCSPH_BINARY="$<TARGET_FILE:wcsph>")
endforeach()
