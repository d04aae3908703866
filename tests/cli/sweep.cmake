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
# The summary says what the table proves (docs/sweep.md "Files"): a default table is a sampled
# scan's, not certified.
set_tests_properties(cli.sweep.drum_radius PROPERTIES PASS_REGULAR_EXPRESSION
  "7790 rows \\(ok 7600, infeasible 190, error 0\\) in [0-9.e-]+ s with 2 threads -> [^\n]*results.csv\ntension intervals not certified \\(a sampled scan; --certify proves them")
set_tests_properties(cli.sweep.merge cli.sweep.merge_same_bytes PROPERTIES FIXTURES_REQUIRED sweep_tables)
# The MPI tests are in sweep_mpi.cmake.
# Certified tables (--certify, docs/model.md §11) with their certified_<i> columns: 1, 2 and 3
# threads (3 with 7-row chunks completing out of order) and two shards merged give the same bytes.
add_test(NAME cli.sweep.certify_t1
         COMMAND vacts sweep ${_sweep_study} --certify --out ${_sweep_out}/c_t1 --threads 1 --no-progress)
add_test(NAME cli.sweep.certify_t2
         COMMAND vacts sweep ${_sweep_study} --certify --out ${_sweep_out}/c_t2 --threads 2 --no-progress)
add_test(NAME cli.sweep.certify_t3
         COMMAND vacts sweep ${_sweep_study} --certify --out ${_sweep_out}/c_t3 --threads 3
                 --chunk-rows 7 --no-progress)
add_test(NAME cli.sweep.certify_shard0
         COMMAND vacts sweep ${_sweep_study} --certify --shard 0/2 --out ${_sweep_out}/c_s0 --no-progress)
add_test(NAME cli.sweep.certify_shard1
         COMMAND vacts sweep ${_sweep_study} --certify --shard 1/2 --out ${_sweep_out}/c_s1 --no-progress)
set_tests_properties(cli.sweep.certify_t1 cli.sweep.certify_t2 cli.sweep.certify_t3
                     cli.sweep.certify_shard0 cli.sweep.certify_shard1 PROPERTIES
                     FIXTURES_SETUP sweep_certified_tables)
# A certified table with no row left unproven says so (one thread: "1 thread").
set_tests_properties(cli.sweep.certify_t1 PROPERTIES PASS_REGULAR_EXPRESSION
  "7790 rows \\(ok 7600, infeasible 190, error 0\\) in [0-9.e-]+ s with 1 thread -> [^\n]*results.csv\ntension intervals certified\n$")
add_test(NAME cli.sweep.certify_merge
         COMMAND vacts merge ${_sweep_out}/c_s0 ${_sweep_out}/c_s1 --out ${_sweep_out}/c_merged)
set_tests_properties(cli.sweep.certify_merge PROPERTIES FIXTURES_REQUIRED sweep_certified_tables
                     FIXTURES_SETUP sweep_certified_merged)
add_test(NAME cli.sweep.certify_columns
         COMMAND ${CMAKE_COMMAND} -DDIR=${_sweep_out}
                 -P ${CMAKE_CURRENT_LIST_DIR}/scripts/certified_tables.cmake)
set_tests_properties(cli.sweep.certify_columns PROPERTIES
                     FIXTURES_REQUIRED "sweep_certified_tables;sweep_certified_merged;sweep_tables")
