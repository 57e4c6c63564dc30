# Velocity tests: kernels, solvers, determinism.
set(_vdir ${CMAKE_CURRENT_LIST_DIR})
pyrograph_add_test(NAME velocity_kernels SOURCES ${_vdir}/test_kernels.cpp LIBS pyrograph::core)
