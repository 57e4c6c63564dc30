# Every test is a Qt Test executable run by ctest.
#   pyrograph_add_test(NAME name SOURCES a.cpp ... LIBS lib ... [LABELS l ...] [ENV K=V ...]
#                      [GL [SCREEN WxHxD]])
# GL: the test needs an OpenGL viewport. Qt 6.4's offscreen platform cannot host QOpenGLWidget
# (it crashes in QPlatformBackingStore::rhiFlush when DISPLAY is set), so such a test runs on xcb
# under xvfb-run when that was found (Mesa's llvmpipe gives OpenGL 4.5 core), on a screen of
# SCREEN (default 1600x1000x24), with the label gl.
find_program(PYROGRAPH_XVFB_RUN xvfb-run)
function(pyrograph_add_test)
  cmake_parse_arguments(T "GL" "NAME;SCREEN" "SOURCES;LIBS;LABELS;ENV" ${ARGN})
  add_executable(${T_NAME} ${T_SOURCES})
  target_link_libraries(${T_NAME} PRIVATE ${T_LIBS} Qt6::Test)
  target_compile_definitions(${T_NAME} PRIVATE
    PYROGRAPH_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    PYROGRAPH_BINARY_DIR="${PROJECT_BINARY_DIR}")
  set_target_properties(${T_NAME} PROPERTIES AUTOMOC ON)
  target_compile_options(${T_NAME} PRIVATE ${PYROGRAPH_WARNINGS})
  if(T_GL)
    if(NOT T_SCREEN)
      set(T_SCREEN 1600x1000x24)
    endif()
    if(PYROGRAPH_XVFB_RUN)
      add_test(NAME ${T_NAME} COMMAND ${PYROGRAPH_XVFB_RUN} -a -s "-screen 0 ${T_SCREEN}" $<TARGET_FILE:${T_NAME}>)
    else()
      add_test(NAME ${T_NAME} COMMAND ${T_NAME})
    endif()
    set(env "QT_QPA_PLATFORM=xcb" ${T_ENV})
    list(APPEND T_LABELS gl)
  else()
    add_test(NAME ${T_NAME} COMMAND ${T_NAME})
    set(env "QT_QPA_PLATFORM=offscreen" ${T_ENV})
  endif()
  set_tests_properties(${T_NAME} PROPERTIES ENVIRONMENT "${env}")
  if(T_LABELS)
    set_tests_properties(${T_NAME} PROPERTIES LABELS "${T_LABELS}")
  endif()
endfunction()

add_subdirectory(core)
add_subdirectory(nodes)
if(PYROGRAPH_BUILD_BAKE)
  add_subdirectory(cli)
endif()
if(PYROGRAPH_BUILD_APP)
  add_subdirectory(app)
endif()
add_subdirectory(reliability)
