include(${CMAKE_CURRENT_SOURCE_DIR}/velocity/tests.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/sim/tests.cmake)
