# Tests mirror the module tree: tests/frontend/foo_test.cc tests
# frontend/.../foo.h. Benchmarks live beside the tests of their module.
add_subdirectory(frontend)
add_subdirectory(backend)
add_subdirectory(calibration)
add_subdirectory(simulation)
add_subdirectory(apps)
