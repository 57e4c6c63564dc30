include(${CMAKE_CURRENT_SOURCE_DIR}/editor/tests.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/viewport/tests.cmake)
