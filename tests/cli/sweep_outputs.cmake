# Output options of `vacts sweep` (docs/model.md §14): columns, filter, top-N, gzip and zstd,
# digits (§9); each against the full table selected independently by pandas, read back by pandas
# (.csv.gz, .csv.zst),
# resumed after SIGINT, and merged from shards (and MPI ranks with -DVACTS_MPI=ON); and
# --continuation (§11b) against the default table. The scenarios are in sweep_outputs.py; the
# paper's drum-radius study (7,790 rows) runs in ~0.2 s per sweep.
set(_out_dir ${CMAKE_CURRENT_BINARY_DIR}/cli_sweep_outputs)
set(_out_study ${PROJECT_SOURCE_DIR}/studies/paper/drum_radius.yaml)
set(_out_mpi "")
if(VACTS_MPI)
  set(_out_mpi ${MPIEXEC_EXECUTABLE})
endif()
foreach(scenario options compress resume merge digits bad continuation)
  add_test(NAME cli.sweep.output.${scenario}
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_LIST_DIR}/sweep_outputs.py ${scenario}
                   $<TARGET_FILE:vacts> ${_out_dir} ${_out_study} ${_out_mpi})
  set_tests_properties(cli.sweep.output.${scenario} PROPERTIES TIMEOUT 120 LABELS cli)
endforeach()
