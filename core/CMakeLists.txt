# core: the vorton fire solver. No Qt. TBB for every per-particle and per-grid-point loop.
# Source lists live beside the sources, one per area.
include(${CMAKE_CURRENT_SOURCE_DIR}/src/velocity/sources.cmake)  # PYRO_CORE_VELOCITY_SOURCES
include(${CMAKE_CURRENT_SOURCE_DIR}/src/sim/sources.cmake)       # PYRO_CORE_SIM_SOURCES

add_library(pyrograph_core STATIC ${PYRO_CORE_VELOCITY_SOURCES} ${PYRO_CORE_SIM_SOURCES})
add_library(pyrograph::core ALIAS pyrograph_core)
target_include_directories(pyrograph_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                          PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(pyrograph_core PUBLIC TBB::tbb Threads::Threads)
target_compile_options(pyrograph_core PRIVATE ${PYROGRAPH_WARNINGS})
set_target_properties(pyrograph_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
