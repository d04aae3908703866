# `vacts sweep` / `vacts merge` from the command line (the thorough checks are in sweep_test).
set(_sweep_study ${PROJECT_SOURCE_DIR}/studies/paper/drum_radius.yaml)
set(_sweep_out ${CMAKE_CURRENT_BINARY_DIR}/cli_sweep)
# A study that does not exist is bad input (status 2).
add_test(NAME cli.sweep.missing_study COMMAND vacts sweep ${_sweep_out}/no-such-study.yaml --out ${_sweep_out}/x)
set_tests_properties(cli.sweep.missing_study PROPERTIES WILL_FAIL TRUE)
# A malformed --shard is a usage error naming what was expected.
add_test(NAME cli.sweep.bad_shard COMMAND vacts sweep ${_sweep_study} --shard 3/3 --out ${_sweep_out}/bad_shard)
set_tests_properties(cli.sweep.bad_shard PROPERTIES PASS_REGULAR_EXPRESSION "expected i/N")
# merge needs --out.
add_test(NAME cli.merge.needs_out COMMAND vacts merge ${_sweep_out}/a)
set_tests_properties(cli.merge.needs_out PROPERTIES WILL_FAIL TRUE)
# The paper's drum-radius study end to end, then two shards merged: same bytes.
add_test(NAME cli.sweep.drum_radius
         COMMAND vacts sweep ${_sweep_study} --out ${_sweep_out}/whole --threads 2 --no-progress)
add_test(NAME cli.sweep.shard0
         COMMAND vacts sweep ${_sweep_study} --shard 0/2 --out ${_sweep_out}/s0 --no-progress)
add_test(NAME cli.sweep.shard1
         COMMAND vacts sweep ${_sweep_study} --shard 1/2 --out ${_sweep_out}/s1 --no-progress)
add_test(NAME cli.sweep.merge COMMAND vacts merge ${_sweep_out}/s0 ${_sweep_out}/s1 --out ${_sweep_out}/merged)
set_tests_properties(cli.sweep.merge PROPERTIES DEPENDS "cli.sweep.shard0;cli.sweep.shard1")
add_test(NAME cli.sweep.merge_same_bytes
         COMMAND ${CMAKE_COMMAND} -E compare_files ${_sweep_out}/whole/results.csv ${_sweep_out}/merged/results.csv)
set_tests_properties(cli.sweep.merge_same_bytes PROPERTIES DEPENDS "cli.sweep.merge;cli.sweep.drum_radius")
set_tests_properties(cli.sweep.drum_radius cli.sweep.shard0 cli.sweep.shard1 PROPERTIES
                     FIXTURES_SETUP sweep_tables)
set_tests_properties(cli.sweep.merge cli.sweep.merge_same_bytes PROPERTIES FIXTURES_REQUIRED sweep_tables)
# The MPI tests are in sweep_mpi.cmake.
