# pyrograph_bake: OpenVDB bake of a compiled scene, one .vdb per frame.
# OpenVDB headers stay inside src/: the public header only names pyrograph types.
add_library(pyrograph_bake STATIC src/vdb_bake.cpp)
add_library(pyrograph::bake ALIAS pyrograph_bake)
target_include_directories(pyrograph_bake PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(pyrograph_bake PUBLIC pyrograph::nodes PRIVATE OpenVDB::openvdb)
target_compile_options(pyrograph_bake PRIVATE ${PYROGRAPH_WARNINGS})
