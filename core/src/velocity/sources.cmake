# Velocity-solver sources (owned by the velocity work).
set(PYRO_CORE_VELOCITY_SOURCES
  ${CMAKE_CURRENT_LIST_DIR}/kernels.cpp
  ${CMAKE_CURRENT_LIST_DIR}/common.cpp
  ${CMAKE_CURRENT_LIST_DIR}/direct.cpp
  ${CMAKE_CURRENT_LIST_DIR}/treecode.cpp
  ${CMAKE_CURRENT_LIST_DIR}/multigrid.cpp
  ${CMAKE_CURRENT_LIST_DIR}/poisson.cpp)
