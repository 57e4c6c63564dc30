# Velocity-solver sources (owned by the velocity work).
set(PYRO_CORE_VELOCITY_SOURCES
  ${CMAKE_CURRENT_LIST_DIR}/kernels.cpp
  ${CMAKE_CURRENT_LIST_DIR}/common.cpp
  ${CMAKE_CURRENT_LIST_DIR}/direct.cpp
  ${CMAKE_CURRENT_LIST_DIR}/treecode.cpp
  ${CMAKE_CURRENT_LIST_DIR}/multigrid.cpp
  ${CMAKE_CURRENT_LIST_DIR}/poisson.cpp)
# The treecode's lane loops call sqrt; without errno semantics GCC can vectorise them
# (results are unchanged: only errno reporting for negative arguments is dropped).
set_source_files_properties(${CMAKE_CURRENT_LIST_DIR}/treecode.cpp PROPERTIES COMPILE_OPTIONS "-fno-math-errno")
