# The live preview: a worker-thread SimulationController and the OpenGL 3.3 core ViewportWidget
# (instanced billboards in the scene's render layers). Shaders are raw string literals in shaders.cpp.
set(CMAKE_AUTOMOC ON)

add_library(pyrograph_viewport STATIC
  simulation_controller.cpp
  frame_cache.cpp
  frame_prep.cpp
  orbit_camera.cpp
  guides.cpp
  shaders.cpp
  viewport_widget.cpp
  synthetic_fire.cpp
)
target_include_directories(pyrograph_viewport PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(pyrograph_viewport PUBLIC pyrograph::nodes Qt6::Widgets Qt6::OpenGL Qt6::OpenGLWidgets
                                         PRIVATE TBB::tbb)
target_compile_options(pyrograph_viewport PRIVATE ${PYROGRAPH_WARNINGS})

# Frames per second drawing the campfire tracer count in three layers (docs/performance.md).
add_executable(pyrograph-viewport-bench viewport_bench.cpp)
target_link_libraries(pyrograph-viewport-bench PRIVATE pyrograph_viewport Qt6::Test)
target_compile_options(pyrograph-viewport-bench PRIVATE ${PYROGRAPH_WARNINGS})
