# `vacts simulate` from the command line (the thorough checks are in sim_test): a 3 s run of the
# paper's experiment system writes both files; a bad `simulate:` section is bad input naming
# file, line, column and path. The inputs are written here so that this file is self-contained.
set(_sim_dir ${CMAKE_CURRENT_BINARY_DIR}/cli_simulate)
file(READ ${PROJECT_SOURCE_DIR}/studies/paper/experiment.yaml _sim_text)
string(REGEX REPLACE "simulate:.*" "" _sim_system "${_sim_text}")
file(WRITE ${_sim_dir}/short.yaml "${_sim_system}simulate:
  duration: 3
  output: {every: 20}
  waypoints:
    - {time: 2, payload: [0, 0, 0.2], lengths: [1.05, 1.05, 1.05]}
")
file(WRITE ${_sim_dir}/bad.yaml "${_sim_system}simulate:
  control: {damping: -1}
")
add_test(NAME cli.simulate.short
         COMMAND vacts simulate ${_sim_dir}/short.yaml --out ${_sim_dir}/out --quiet)
set_tests_properties(cli.simulate.short PROPERTIES FIXTURES_SETUP sim_out)
add_test(NAME cli.simulate.summary COMMAND ${CMAKE_COMMAND} -E cat ${_sim_dir}/out/summary.json)
set_tests_properties(cli.simulate.summary PROPERTIES FIXTURES_REQUIRED sim_out
                     PASS_REGULAR_EXPRESSION "\"simulated_seconds_per_wall_second\"")
add_test(NAME cli.simulate.trajectory COMMAND ${CMAKE_COMMAND} -E cat ${_sim_dir}/out/trajectory.csv)
set_tests_properties(cli.simulate.trajectory PROPERTIES FIXTURES_REQUIRED sim_out
                     PASS_REGULAR_EXPRESSION "^t,x_p,y_p,z_p")
add_test(NAME cli.simulate.bad_status COMMAND vacts simulate ${_sim_dir}/bad.yaml --out ${_sim_dir}/bad)
set_tests_properties(cli.simulate.bad_status PROPERTIES WILL_FAIL TRUE)
add_test(NAME cli.simulate.bad_message COMMAND vacts simulate ${_sim_dir}/bad.yaml --out ${_sim_dir}/bad)
set_tests_properties(cli.simulate.bad_message PROPERTIES
                     PASS_REGULAR_EXPRESSION "bad.yaml:[0-9]+:[0-9]+: simulate.control.damping")
add_test(NAME cli.simulate.needs_out COMMAND vacts simulate ${_sim_dir}/short.yaml)
set_tests_properties(cli.simulate.needs_out PROPERTIES WILL_FAIL TRUE)
