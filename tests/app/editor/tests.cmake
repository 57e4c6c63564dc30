# Editor GUI tests: QTest drives real widgets under QT_QPA_PLATFORM=offscreen (the flipbook
# test, which needs viewport pixels, on xcb under xvfb-run).
pyrograph_add_test(NAME editor_canvas
  SOURCES ${CMAKE_CURRENT_LIST_DIR}/canvas_tests.cpp
  LIBS pyrograph_editor
  LABELS gui editor)
pyrograph_add_test(NAME editor_files
  SOURCES ${CMAKE_CURRENT_LIST_DIR}/file_tests.cpp
  LIBS pyrograph_editor
  LABELS gui editor)
# The View menu's viewer preferences (preview resolution, guides, the flipbook frame), that they
# are remembered, and the key-light drag. GL: those items need the 3D preview.
pyrograph_add_test(NAME editor_view GL
  SOURCES ${CMAKE_CURRENT_LIST_DIR}/view_tests.cpp
  LIBS pyrograph_editor
  LABELS gui editor)
# The timeline: scrubbing, stepping and playing the preview's cached frames.
pyrograph_add_test(NAME editor_timeline
  SOURCES ${CMAKE_CURRENT_LIST_DIR}/timeline_tests.cpp
  LIBS pyrograph_editor
  LABELS gui editor)
# Flipbook motion vectors against their definition (no GL, no window).
pyrograph_add_test(NAME editor_motion_vectors
  SOURCES ${CMAKE_CURRENT_LIST_DIR}/motion_tests.cpp
  LIBS pyrograph_editor
  LABELS editor)
# The Help menu's windows (user guide, shortcuts, About).
pyrograph_add_test(NAME editor_help
  SOURCES ${CMAKE_CURRENT_LIST_DIR}/help_tests.cpp
  LIBS pyrograph_editor
  LABELS gui editor)
target_compile_definitions(editor_help PRIVATE PYROGRAPH_EXPECTED_VERSION="${PROJECT_VERSION}")
# Crash recovery: the test re-runs itself as an editor that is killed after its autosave.
pyrograph_add_test(NAME editor_recovery
  SOURCES ${CMAKE_CURRENT_LIST_DIR}/recovery_tests.cpp
  LIBS pyrograph_editor
  LABELS gui editor)
# Bake VDB dialog (progress and cancel); the frames are read back with OpenVDB.
if(TARGET pyrograph_bake)
  pyrograph_add_test(NAME editor_bake
    SOURCES ${CMAKE_CURRENT_LIST_DIR}/bake_tests.cpp
    LIBS pyrograph_editor pyrograph_bake OpenVDB::openvdb
    LABELS gui editor)
endif()
# Flipbook export renders through the viewport, so it needs QOpenGLWidget (GL: xcb under xvfb-run).
# It also runs the editor's `pyrograph FILE --flipbook OUT.png`.
pyrograph_add_test(NAME editor_flipbook GL
  SOURCES ${CMAKE_CURRENT_LIST_DIR}/flipbook_tests.cpp
  LIBS pyrograph_editor
  LABELS gui editor)
add_dependencies(editor_flipbook pyrograph)
# QA probes (crashes, hangs, lost work) driving the editor as an impatient artist would. GL, so
# the flipbook probes get an OpenGL viewport; probes that may crash run in a child process of the
# test.
pyrograph_add_test(NAME editor_probe GL
  SOURCES ${CMAKE_CURRENT_LIST_DIR}/editor_probe_test.cpp
  LIBS pyrograph_editor
  LABELS gui editor)
