# pyrograph-cli: headless validate / simulate / bake / export / bench. No Qt.
add_executable(pyrograph-cli
  main.cpp cli.cpp validate.cpp simulate.cpp bake.cpp export.cpp bench.cpp)
target_link_libraries(pyrograph-cli PRIVATE pyrograph::nodes pyrograph::bake TBB::tbb)
target_compile_options(pyrograph-cli PRIVATE ${PYROGRAPH_WARNINGS})
install(TARGETS pyrograph-cli RUNTIME DESTINATION bin)
