# Editor GUI tests: QTest drives real widgets under QT_QPA_PLATFORM=offscreen.
pyrograph_add_test(NAME editor_canvas
  SOURCES ${CMAKE_CURRENT_LIST_DIR}/canvas_tests.cpp
  LIBS pyrograph_editor
  LABELS gui editor)
pyrograph_add_test(NAME editor_files
  SOURCES ${CMAKE_CURRENT_LIST_DIR}/file_tests.cpp
  LIBS pyrograph_editor
  LABELS gui editor)
