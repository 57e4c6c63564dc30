# Viewport tests. Pixel tests need an OpenGL 3.3 context and a platform that hosts QOpenGLWidget,
# so they are GL tests (tests/CMakeLists.txt: xcb under xvfb-run).
set(_vpdir ${CMAKE_CURRENT_LIST_DIR})

# CPU side only (sorting, culling, light): no GL, no X server.
pyrograph_add_test(NAME viewport_frame_prep SOURCES ${_vpdir}/test_frame_prep.cpp LIBS pyrograph_viewport
                   LABELS viewport)
# The automatic preview resolution's rule (no GL either).
pyrograph_add_test(NAME viewport_preview_resolution SOURCES ${_vpdir}/test_preview_resolution.cpp
                   LIBS pyrograph_viewport LABELS viewport)
# The timeline's frame cache, and that the controller fills it (no GL either).
pyrograph_add_test(NAME viewport_frame_cache SOURCES ${_vpdir}/test_frame_cache.cpp LIBS pyrograph_viewport
                   LABELS viewport)
# The guides' geometry (no GL either).
pyrograph_add_test(NAME viewport_guides_lie_on_what_they_outline SOURCES ${_vpdir}/test_guides.cpp
                   LIBS pyrograph_viewport LABELS viewport)
# The controller steps on its own thread (needs no GL either).
pyrograph_add_test(NAME viewport_controller SOURCES ${_vpdir}/test_simulation_controller.cpp
                   LIBS pyrograph_viewport LABELS viewport)

# Pixel tests (GL: xcb under xvfb-run).
pyrograph_add_test(NAME viewport_pixels GL SCREEN 1280x800x24 SOURCES ${_vpdir}/test_viewport_pixels.cpp
                   LIBS pyrograph_viewport LABELS viewport)
