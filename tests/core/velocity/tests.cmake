# Velocity tests: kernels, solvers, determinism.
set(_vdir ${CMAKE_CURRENT_LIST_DIR})
pyrograph_add_test(NAME velocity_kernels SOURCES ${_vdir}/test_kernels.cpp LIBS pyrograph::core)
# The kernel test also checks the treecode's internal lane kernels (core/src/velocity/kernels.h)
# and its nodes' moments (core/src/velocity/solvers.h).
target_include_directories(velocity_kernels PRIVATE ${_vdir}/../../../core/src)
pyrograph_add_test(NAME velocity_solvers SOURCES ${_vdir}/test_solvers.cpp LIBS pyrograph::core)
pyrograph_add_test(NAME velocity_determinism SOURCES ${_vdir}/test_determinism.cpp LIBS pyrograph::core
                   LABELS threads)
