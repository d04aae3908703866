# `vacts simulate` on a rigid payload (docs/simulation.md, docs/model.md §13): six quadrotors, one
# cable each, carry the 2 kg platform of studies/paper/rigid_platform.yaml through a take-off,
# a hover and a 15 deg yaw turn; exit 0, both files, payload_error and payload_attitude_error with
# mean errors < 5 cm and < 2 deg, faster than 10 x real time (checked by
# scripts/check_rigid_summary.cmake). Bad attitude waypoints are bad input (exit 2) naming file,
# line, column and path.
set(_simr_dir ${CMAKE_CURRENT_BINARY_DIR}/cli_simulate_rigid)
file(READ ${PROJECT_SOURCE_DIR}/studies/paper/rigid_platform.yaml _simr_text)
string(REGEX REPLACE "simulate:.*" "" _simr_system "${_simr_text}")
file(WRITE ${_simr_dir}/turn.yaml "${_simr_system}simulate:
  control: {moment_feedforward: true, tension_min: 1.0}
  output: {every: 20}
  waypoints:
    - {time: 5, payload: [0, 0, 1.0]}
    - {time: 7}
    - {time: 11, attitude: [0, 0, 15]}
    - {time: 13}
")
file(WRITE ${_simr_dir}/bad_pitch.yaml "${_simr_system}simulate:
  waypoints:
    - {time: 5, attitude: [0, 95, 15]}
")
file(READ ${PROJECT_SOURCE_DIR}/studies/paper/experiment.yaml _simr_point)
string(REGEX REPLACE "simulate:.*" "" _simr_point "${_simr_point}")
file(WRITE ${_simr_dir}/bad_point.yaml "${_simr_point}simulate:
  waypoints:
    - {time: 5, attitude: [0, 0, 15]}
")
add_test(NAME cli.simulate.rigid_turn
         COMMAND vacts simulate ${_simr_dir}/turn.yaml --out ${_simr_dir}/out --quiet)
set_tests_properties(cli.simulate.rigid_turn PROPERTIES FIXTURES_SETUP sim_rigid_out)
add_test(NAME cli.simulate.rigid_summary
         COMMAND ${CMAKE_COMMAND} -DSUMMARY=${_simr_dir}/out/summary.json
                 -DTRAJECTORY=${_simr_dir}/out/trajectory.csv
                 # The speed is a property of the optimised build: under ASan and UBSan (about 4x
                 # slower) the run is checked for everything but its real-time factor.
                 -DMIN_SPEED=$<IF:$<BOOL:${VACTS_SANITIZE}>,0,10>
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/scripts/check_rigid_summary.cmake)
set_tests_properties(cli.simulate.rigid_summary PROPERTIES FIXTURES_REQUIRED sim_rigid_out)
foreach(_bad bad_pitch bad_point)
  add_test(NAME cli.simulate.rigid_${_bad}
           COMMAND ${CMAKE_COMMAND} -DVACTS=$<TARGET_FILE:vacts> -DSTUDY=${_simr_dir}/${_bad}.yaml
                   -DOUT=${_simr_dir}/${_bad}
                   "-DPATTERN=${_bad}.yaml:[0-9]+:[0-9]+: simulate.waypoints\\[0\\].attitude"
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/scripts/expect_bad_simulate.cmake)
endforeach()
