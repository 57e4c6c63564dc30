# libFuzzer target over load + validate + compile + runtime round trip + a few steps.
# Configure with clang (scripts/fuzz.sh does all of this):
#   CC=clang-14 CXX=clang++-14 cmake -S . -B build-fuzz -G Ninja -DPYROGRAPH_FUZZ=ON \
#     -DBUILD_TESTING=OFF -DPYROGRAPH_BUILD_APP=OFF -DPYROGRAPH_BUILD_BAKE=OFF
# The libraries get coverage instrumentation and ASan (-fsanitize=fuzzer-no-link,address);
# the harness links the fuzzer runtime with ASan and UBSan.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "PYROGRAPH_FUZZ=ON needs clang (e.g. CC=clang-14 CXX=clang++-14)")
endif()

set(PYRO_FUZZ_LIB_FLAGS -fsanitize=fuzzer-no-link,address -fno-omit-frame-pointer)
foreach(lib pyrograph_core pyrograph_nodes)
  target_compile_options(${lib} PRIVATE ${PYRO_FUZZ_LIB_FLAGS})
endforeach()

set(PYRO_FUZZ_FLAGS -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
add_executable(pyrograph-fuzz-preset fuzz_preset.cpp harness.cpp)
target_link_libraries(pyrograph-fuzz-preset PRIVATE pyrograph::nodes pyrograph::core)
target_compile_options(pyrograph-fuzz-preset PRIVATE ${PYRO_FUZZ_FLAGS} ${PYROGRAPH_WARNINGS})
target_link_options(pyrograph-fuzz-preset PRIVATE ${PYRO_FUZZ_FLAGS})
