# Surface reconstruction tests: all `unit` (each under a second).
wcsph_module_tests(surface LIBRARIES surface validation)
