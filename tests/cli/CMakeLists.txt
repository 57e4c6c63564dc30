# CLI tests: run the built pyrograph-cli (path from a compile definition) via QProcess, and
# open its .vdb output with OpenVDB.
function(pyrograph_cli_test name source)
  cmake_parse_arguments(C "" "" "LIBS;LABELS" ${ARGN})
  pyrograph_add_test(NAME ${name} SOURCES ${source} LIBS pyrograph::nodes ${C_LIBS} LABELS cli ${C_LABELS})
  target_compile_definitions(${name} PRIVATE PYROGRAPH_CLI_PATH="$<TARGET_FILE:pyrograph-cli>")
  add_dependencies(${name} pyrograph-cli)
endfunction()

pyrograph_cli_test(validate_accepts_every_shipped_preset validate_presets_test.cpp)
pyrograph_cli_test(bad_input_exits_non_zero_with_file_and_problem_named bad_input_test.cpp)
pyrograph_cli_test(one_thread_and_two_thread_dumps_are_identical thread_dumps_test.cpp LABELS threads)
pyrograph_cli_test(bench_copies_run_the_same_simulation_as_one_run bench_copies_test.cpp LABELS threads)
pyrograph_cli_test(bench_latency_reports_a_round_trip_between_two_cpus bench_latency_test.cpp LABELS threads)
pyrograph_cli_test(the_runtime_export_simulates_to_a_dump_identical_to_the_presets_own runtime_dump_test.cpp)
pyrograph_cli_test(a_bake_writes_the_five_grids bake_grids_test.cpp LIBS pyrograph::bake OpenVDB::openvdb)
pyrograph_cli_test(a_cancelled_bake_leaves_only_whole_frames cancelled_bake_test.cpp LIBS pyrograph::bake OpenVDB::openvdb)
