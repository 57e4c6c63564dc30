# nodes: graph model, node declarations, presets, compiler and runtime loader.
# No Qt at all, so a game can link it with core.
include(${CMAKE_CURRENT_SOURCE_DIR}/src/sources.cmake)  # PYRO_NODES_SOURCES

add_library(pyrograph_nodes STATIC ${PYRO_NODES_SOURCES})
add_library(pyrograph::nodes ALIAS pyrograph_nodes)
target_include_directories(pyrograph_nodes PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                           PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(pyrograph_nodes PUBLIC pyrograph::core nlohmann_json::nlohmann_json)
target_compile_options(pyrograph_nodes PRIVATE ${PYROGRAPH_WARNINGS})
add_subdirectory(tools)
