# pyrograph-gen-docs: regenerates docs/nodes.md from the node declarations.
add_executable(pyrograph-gen-docs gen_docs.cpp)
target_link_libraries(pyrograph-gen-docs PRIVATE pyrograph::nodes)
target_compile_options(pyrograph-gen-docs PRIVATE ${PYROGRAPH_WARNINGS})

# pyrograph-format-preset: rewrites presets in canonical form.
add_executable(pyrograph-format-preset format_preset.cpp)
target_link_libraries(pyrograph-format-preset PRIVATE pyrograph::nodes)
target_compile_options(pyrograph-format-preset PRIVATE ${PYROGRAPH_WARNINGS})
