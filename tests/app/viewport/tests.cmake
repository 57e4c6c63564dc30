# Viewport tests. Pixel tests need an OpenGL 3.3 context and a platform that hosts QOpenGLWidget:
# Qt 6.4's offscreen platform does not ("QOpenGLWidget is not supported on this platform", and it
# crashes in QPlatformBackingStore::rhiFlush when DISPLAY is set), so they run on xcb under
# xvfb-run, where Mesa's llvmpipe gives an OpenGL 4.5 core context.
set(_vpdir ${CMAKE_CURRENT_LIST_DIR})
find_program(PYROGRAPH_XVFB_RUN xvfb-run)

# CPU side only (sorting, culling, light): no GL, no X server.
pyrograph_add_test(NAME viewport_frame_prep SOURCES ${_vpdir}/test_frame_prep.cpp LIBS pyrograph_viewport
                   LABELS viewport)
# The automatic preview resolution's rule (no GL either).
pyrograph_add_test(NAME viewport_preview_resolution SOURCES ${_vpdir}/test_preview_resolution.cpp
                   LIBS pyrograph_viewport LABELS viewport)
# The timeline's frame cache, and that the controller fills it (no GL either).
pyrograph_add_test(NAME viewport_frame_cache SOURCES ${_vpdir}/test_frame_cache.cpp LIBS pyrograph_viewport
                   LABELS viewport)
# The controller steps on its own thread (needs no GL either).
pyrograph_add_test(NAME viewport_controller SOURCES ${_vpdir}/test_simulation_controller.cpp
                   LIBS pyrograph_viewport LABELS viewport)

# Pixel tests: registered by hand so the command can be wrapped in xvfb-run.
add_executable(viewport_pixels ${_vpdir}/test_viewport_pixels.cpp)
target_link_libraries(viewport_pixels PRIVATE pyrograph_viewport Qt6::Test)
set_target_properties(viewport_pixels PROPERTIES AUTOMOC ON)
target_compile_definitions(viewport_pixels PRIVATE PYROGRAPH_BINARY_DIR="${PROJECT_BINARY_DIR}")
if(PYROGRAPH_XVFB_RUN)
  add_test(NAME viewport_pixels
           COMMAND ${PYROGRAPH_XVFB_RUN} -a -s "-screen 0 1280x800x24" $<TARGET_FILE:viewport_pixels>)
else()
  add_test(NAME viewport_pixels COMMAND viewport_pixels)
endif()
set_tests_properties(viewport_pixels PROPERTIES ENVIRONMENT "QT_QPA_PLATFORM=xcb" LABELS "viewport;gl")
