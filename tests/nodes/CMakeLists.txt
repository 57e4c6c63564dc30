# nodes tests: graph model, node types, validation, presets, runtime export, docs.
pyrograph_add_test(NAME nodes_each_node_type_compiles SOURCES node_types_test.cpp helpers.h
                   LIBS pyrograph::nodes LABELS nodes)
pyrograph_add_test(NAME nodes_every_validation_error_is_reported SOURCES validation_test.cpp helpers.h
                   LIBS pyrograph::nodes LABELS nodes)
pyrograph_add_test(NAME nodes_graph_refuses_illegal_wires SOURCES graph_test.cpp helpers.h
                   LIBS pyrograph::nodes LABELS nodes)
pyrograph_add_test(NAME nodes_presets_round_trip_migrate_and_refuse_bad_input SOURCES preset_test.cpp helpers.h
                   LIBS pyrograph::nodes LABELS nodes)
