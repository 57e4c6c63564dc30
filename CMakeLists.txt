cmake_minimum_required(VERSION 3.25)
project(Pyrograph VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(PYROGRAPH_BUILD_APP "Build the Qt editor (app/editor)" ON)
option(PYROGRAPH_BUILD_BAKE "Build the OpenVDB bake library and the CLI" ON)
option(PYROGRAPH_FUZZ "Build the libFuzzer target (needs clang)" OFF)
option(PYROGRAPH_SANITIZE "Sanitizers to enable, e.g. address,undefined or thread" "")
set(PYROGRAPH_ARCH "" CACHE STRING
    "Target ISA for core and nodes, e.g. x86-64-v3 (AVX2, FMA) or native; empty = the compiler's default")
include(CTest)

find_program(PYROGRAPH_CCACHE ccache)
if(PYROGRAPH_CCACHE)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${PYROGRAPH_CCACHE})
endif()

# Qt's emit/foreach/signals macros break TBB and OpenVDB headers.
add_compile_definitions(QT_NO_KEYWORDS)

# A game that ships AVX2 builds gets the solver's lane loops 8 wide instead of 4.
if(PYROGRAPH_ARCH)
  add_compile_options(-march=${PYROGRAPH_ARCH})
endif()

if(PYROGRAPH_SANITIZE)
  add_compile_options(-fsanitize=${PYROGRAPH_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=${PYROGRAPH_SANITIZE})
endif()

# Debian 12 ships FindOpenVDB.cmake here; find TBB by CONFIG first so OpenVDB's FindTBB
# does not shadow oneTBB's own package.
list(APPEND CMAKE_MODULE_PATH /usr/lib/x86_64-linux-gnu/cmake/OpenVDB)
find_package(TBB CONFIG REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Threads REQUIRED)

# -Wno-psabi: GCC notes that an 8-float vector returned by value (the padded samplers in
# grid.h, always inlined) would be passed differently with AVX; no such value crosses a call.
set(PYROGRAPH_WARNINGS -Wall -Wextra -Wno-unused-parameter -Wno-psabi)

add_subdirectory(core)
add_subdirectory(nodes)

if(PYROGRAPH_BUILD_BAKE OR PYROGRAPH_BUILD_APP)
  find_package(OpenVDB REQUIRED)
endif()
if(PYROGRAPH_BUILD_APP OR BUILD_TESTING)
  find_package(Qt6 REQUIRED COMPONENTS Core Gui Widgets OpenGL OpenGLWidgets Test)
endif()

if(PYROGRAPH_BUILD_BAKE)
  add_subdirectory(nodes/bake)
  add_subdirectory(app/cli)
endif()
if(PYROGRAPH_BUILD_APP)
  add_subdirectory(app/viewport)
  add_subdirectory(app/editor)
endif()
if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
if(PYROGRAPH_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
