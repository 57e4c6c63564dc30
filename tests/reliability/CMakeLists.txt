# reliability tests: the bad-input corpus, the runtime loader under damage, the CLI on bad
# input, atomic saves under SIGKILL, extreme settings, and the fuzz corpus replay.
# Also builds pyrograph-soak (scripts/soak.sh), which runs outside ctest.

add_library(pyrograph_reliability_support STATIC
  corpus.cpp mutate.cpp big_graph.cpp ${PROJECT_SOURCE_DIR}/tests/fuzz/harness.cpp)
target_link_libraries(pyrograph_reliability_support PUBLIC pyrograph::nodes pyrograph::core)
target_compile_definitions(pyrograph_reliability_support PRIVATE
  PYROGRAPH_SOURCE_DIR="${PROJECT_SOURCE_DIR}" PYROGRAPH_BINARY_DIR="${PROJECT_BINARY_DIR}")
target_compile_options(pyrograph_reliability_support PRIVATE ${PYROGRAPH_WARNINGS})

pyrograph_add_test(NAME every_bad_file_is_refused_with_file_path_and_problem_named
  SOURCES bad_input_test.cpp LIBS pyrograph_reliability_support LABELS reliability)

pyrograph_add_test(NAME the_runtime_loader_returns_an_error_and_never_throws
  SOURCES runtime_loader_test.cpp LIBS pyrograph_reliability_support LABELS reliability)

pyrograph_add_test(NAME the_fuzz_corpus_replays_without_a_violation
  SOURCES corpus_replay_test.cpp LIBS pyrograph_reliability_support LABELS reliability fuzz)

add_executable(pyrograph-save-loop save_loop.cpp)
target_link_libraries(pyrograph-save-loop PRIVATE pyrograph_reliability_support)
pyrograph_add_test(NAME killing_the_process_in_the_middle_of_a_save_leaves_the_previous_file_intact
  SOURCES atomic_save_test.cpp LIBS pyrograph_reliability_support LABELS reliability)
target_compile_definitions(killing_the_process_in_the_middle_of_a_save_leaves_the_previous_file_intact
  PRIVATE PYROGRAPH_SAVE_LOOP_PATH="$<TARGET_FILE:pyrograph-save-loop>")
add_dependencies(killing_the_process_in_the_middle_of_a_save_leaves_the_previous_file_intact pyrograph-save-loop)

pyrograph_add_test(NAME no_nan_or_inf_at_extreme_but_valid_settings
  SOURCES extreme_settings_test.cpp LIBS pyrograph_reliability_support LABELS reliability)

# The CLI test skips itself when pyrograph-cli is not part of this build.
pyrograph_add_test(NAME the_cli_exits_non_zero_with_a_message_and_never_crashes_or_hangs
  SOURCES cli_test.cpp LIBS pyrograph_reliability_support LABELS reliability cli)
if(TARGET pyrograph-cli)
  target_compile_definitions(the_cli_exits_non_zero_with_a_message_and_never_crashes_or_hangs
    PRIVATE PYROGRAPH_CLI_PATH="$<TARGET_FILE:pyrograph-cli>")
  add_dependencies(the_cli_exits_non_zero_with_a_message_and_never_crashes_or_hangs pyrograph-cli)
endif()

add_executable(pyrograph-soak soak.cpp)
target_link_libraries(pyrograph-soak PRIVATE pyrograph_reliability_support)
target_compile_definitions(pyrograph-soak PRIVATE
  PYROGRAPH_SOURCE_DIR="${PROJECT_SOURCE_DIR}" PYROGRAPH_BINARY_DIR="${PROJECT_BINARY_DIR}")
# The sanitizer builds exist for ctest; there the soak tool is built only on request
# (cmake --build build-asan --target pyrograph-soak).
if(PYROGRAPH_SANITIZE)
  set_target_properties(pyrograph-soak PROPERTIES EXCLUDE_FROM_ALL ON)
endif()
