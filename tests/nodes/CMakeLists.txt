# nodes tests: graph model, node types, validation, presets, runtime export, docs.
pyrograph_add_test(NAME nodes_each_node_type_compiles SOURCES node_types_test.cpp helpers.h
                   LIBS pyrograph::nodes LABELS nodes)
pyrograph_add_test(NAME nodes_every_validation_error_is_reported SOURCES validation_test.cpp helpers.h
                   LIBS pyrograph::nodes LABELS nodes)
# The smoke's self-shadowing (pyrograph/nodes/render.h) against Beer-Lambert's law.
pyrograph_add_test(NAME nodes_self_shadowing_follows_beer_lambert SOURCES self_shadowing_test.cpp
                   LIBS pyrograph::nodes LABELS nodes)
pyrograph_add_test(NAME nodes_graph_refuses_illegal_wires SOURCES graph_test.cpp helpers.h
                   LIBS pyrograph::nodes LABELS nodes)
pyrograph_add_test(NAME nodes_presets_round_trip_migrate_and_refuse_bad_input SOURCES preset_test.cpp helpers.h
                   LIBS pyrograph::nodes LABELS nodes)
pyrograph_add_test(NAME nodes_docs_are_up_to_date SOURCES docs_test.cpp
                   LIBS pyrograph::nodes LABELS nodes)

# docs/runtime.md's code example is compiled from the document itself.
set(_runtime_md ${PROJECT_SOURCE_DIR}/docs/runtime.md)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${_runtime_md})
file(READ ${_runtime_md} _runtime_text)
string(REGEX MATCH "```cpp\n([^`]*)```" _runtime_block "${_runtime_text}")
if(NOT CMAKE_MATCH_1)
  message(FATAL_ERROR "docs/runtime.md has no ```cpp example")
endif()
file(GENERATE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/runtime_example.cpp CONTENT "${CMAKE_MATCH_1}")
pyrograph_add_test(NAME nodes_runtime_export_matches_the_preset
                   SOURCES runtime_test.cpp helpers.h presets_list.h ${CMAKE_CURRENT_BINARY_DIR}/runtime_example.cpp
                   LIBS pyrograph::nodes LABELS nodes)
pyrograph_add_test(NAME nodes_every_shipped_preset_runs_300_frames SOURCES shipped_presets_test.cpp presets_list.h
                   LIBS pyrograph::nodes LABELS nodes)
# One ctest entry per preset (a data row each), so each stays short and they run in parallel;
# the all-presets entry above is kept for a plain run of the executable but not run by ctest.
set_tests_properties(nodes_every_shipped_preset_runs_300_frames PROPERTIES DISABLED TRUE)
foreach(_preset seed-ball candle campfire torch fireball smoke-plume blue-magic fire-whirl)
  add_test(NAME nodes_shipped_preset_${_preset}_runs_300_frames
           COMMAND nodes_every_shipped_preset_runs_300_frames loadsCompilesAndRuns300Frames:${_preset})
  set_tests_properties(nodes_shipped_preset_${_preset}_runs_300_frames PROPERTIES
                       ENVIRONMENT "QT_QPA_PLATFORM=offscreen" LABELS nodes)
endforeach()
