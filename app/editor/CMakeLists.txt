# The Qt 6 editor `pyrograph`: document + undo, node canvas, inspector, main window.
# Everything but main() is the library pyrograph_editor so the GUI tests can link it.
set(CMAKE_AUTOMOC ON)

set(PYRO_EDITOR_SOURCES
  document.cpp
  commands.cpp
  clipboard.cpp
  node_canvas.cpp
  add_node_popup.cpp
  inspector.cpp
  autosave.cpp
  file_actions.cpp
  flipbook.cpp
  six_way.cpp
  motion_vectors.cpp
  presets_browser.cpp
  timeline.cpp
  help.cpp
  main_window.cpp
  app_paths.cpp
)

add_library(pyrograph_editor STATIC ${PYRO_EDITOR_SOURCES})
target_include_directories(pyrograph_editor PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
                                                   ${PROJECT_SOURCE_DIR}/app/viewport)
target_link_libraries(pyrograph_editor PUBLIC pyrograph::nodes Qt6::Widgets Qt6::OpenGLWidgets)
if(TARGET pyrograph_viewport)
  target_link_libraries(pyrograph_editor PUBLIC pyrograph_viewport)
endif()
if(TARGET pyrograph_bake)
  target_sources(pyrograph_editor PRIVATE bake_dialog.cpp)
  target_link_libraries(pyrograph_editor PUBLIC pyrograph_bake)
  target_compile_definitions(pyrograph_editor PUBLIC PYROGRAPH_HAVE_BAKE=1)
endif()
target_compile_definitions(pyrograph_editor PUBLIC
  PYROGRAPH_SOURCE_PRESETS="${PROJECT_SOURCE_DIR}/presets"
  PYROGRAPH_SOURCE_DOCS="${PROJECT_SOURCE_DIR}/docs"
  PYROGRAPH_VERSION="${PROJECT_VERSION}")
target_compile_options(pyrograph_editor PRIVATE ${PYROGRAPH_WARNINGS})

add_executable(pyrograph main.cpp)
target_link_libraries(pyrograph PRIVATE pyrograph_editor)
target_compile_options(pyrograph PRIVATE ${PYROGRAPH_WARNINGS})
