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
# The View menu's viewer preferences (preview resolution), and that they are remembered.
pyrograph_add_test(NAME editor_view
  SOURCES ${CMAKE_CURRENT_LIST_DIR}/view_tests.cpp
  LIBS pyrograph_editor
  LABELS gui editor)
# The timeline: scrubbing, stepping and playing the preview's cached frames.
pyrograph_add_test(NAME editor_timeline
  SOURCES ${CMAKE_CURRENT_LIST_DIR}/timeline_tests.cpp
  LIBS pyrograph_editor
  LABELS gui editor)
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
# Flipbook export renders through the viewport, so it needs QOpenGLWidget: xcb under xvfb-run
# (Qt 6.4's offscreen platform cannot host it; see tests/app/viewport/tests.cmake).
find_program(PYROGRAPH_XVFB_RUN xvfb-run)
add_executable(editor_flipbook ${CMAKE_CURRENT_LIST_DIR}/flipbook_tests.cpp)
target_link_libraries(editor_flipbook PRIVATE pyrograph_editor Qt6::Test)
set_target_properties(editor_flipbook PROPERTIES AUTOMOC ON)
target_compile_definitions(editor_flipbook PRIVATE
  PYROGRAPH_SOURCE_DIR="${PROJECT_SOURCE_DIR}" PYROGRAPH_BINARY_DIR="${PROJECT_BINARY_DIR}")
if(PYROGRAPH_XVFB_RUN)
  add_test(NAME editor_flipbook
           COMMAND ${PYROGRAPH_XVFB_RUN} -a -s "-screen 0 1600x1000x24" $<TARGET_FILE:editor_flipbook>)
else()
  add_test(NAME editor_flipbook COMMAND editor_flipbook)
endif()
set_tests_properties(editor_flipbook PROPERTIES ENVIRONMENT "QT_QPA_PLATFORM=xcb" LABELS "gui;editor;gl")
# QA probes (crashes, hangs, lost work) driving the editor as an impatient artist would. Runs on
# xcb under xvfb-run so the flipbook probes get an OpenGL viewport; probes that may crash run
# in a child process of the test.
add_executable(editor_probe ${CMAKE_CURRENT_LIST_DIR}/editor_probe_test.cpp)
target_link_libraries(editor_probe PRIVATE pyrograph_editor Qt6::Test)
set_target_properties(editor_probe PROPERTIES AUTOMOC ON)
target_compile_definitions(editor_probe PRIVATE
  PYROGRAPH_SOURCE_DIR="${PROJECT_SOURCE_DIR}" PYROGRAPH_BINARY_DIR="${PROJECT_BINARY_DIR}")
target_compile_options(editor_probe PRIVATE ${PYROGRAPH_WARNINGS})
if(PYROGRAPH_XVFB_RUN)
  add_test(NAME editor_probe
           COMMAND ${PYROGRAPH_XVFB_RUN} -a -s "-screen 0 1600x1000x24" $<TARGET_FILE:editor_probe>)
else()
  add_test(NAME editor_probe COMMAND editor_probe)
endif()
set_tests_properties(editor_probe PROPERTIES ENVIRONMENT "QT_QPA_PLATFORM=xcb" LABELS "gui;editor;gl")
