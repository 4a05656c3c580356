# Atomic file tests: all `unit`.
wcsph_module_tests(io LIBRARIES io)
