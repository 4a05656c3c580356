# Renderer tests: all `unit` (each under ~4 s).
wcsph_module_tests(render LIBRARIES render)
