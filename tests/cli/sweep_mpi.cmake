# `mpirun -np K vacts sweep` (configure with -DVACTS_MPI=ON; scripts/build.sh does): the ranks
# write the single-process table. The scenarios are in sweep_mpi.sh; every test has a TIMEOUT
# (a deadlock must fail, not block CI) and the script runs each mpirun under `timeout` as well.
if(VACTS_MPI)
  set(_mpi_dir ${CMAKE_CURRENT_BINARY_DIR}/cli_sweep_mpi)
  set(_mpi_script ${CMAKE_CURRENT_LIST_DIR}/sweep_mpi.sh)
  # The case study of docs/model.md §7 with rows of all three statuses: thrust_min 3 with
  # thrust_max 2 breaks thrust_min <= thrust_max (error rows), small inclinations and the low
  # thrust bound are infeasible. 340 rows: not a multiple of the chunk sizes used (7, 13).
  set(_mpi_system "vacts: 1
name: NAME
system:
  quadrotor: {mass: 1.05, com: [0, 0, -0.02], arm_length: 0.125, k_f: 3.55e-6, k_m: 5.4e-8,
              thrust_min: 0.0, thrust_max: 4.5}
  winch: {mass: 0.15, drum_radius: 0.02, torque_max: 0.5886, axial_offset: 0.02}
  payload: {type: point, mass: 1.0}
  cables:
    - {quadrotor: 0, azimuth: 0,    inclination: 50}
    - {quadrotor: 1, azimuth: 120,  inclination: 50}
    - {quadrotor: 2, azimuth: -120, inclination: 50}
sweep:
  - {path: quadrotor.thrust_min, values: [0, 3]}
  - {path: quadrotor.thrust_max, values: [2, 4.5]}
")
  string(REPLACE "NAME" "mpi_mixed" _mpi_mixed "${_mpi_system}")
  file(WRITE ${_mpi_dir}/mixed.yaml "${_mpi_mixed}  - {path: winch.drum_radius, values: {from: 0.005, to: 0.05, count: 5}}
  - {path: \"cables[*].inclination\", values: {from: 0, to: 80, step: 5}}
")
  # Stopped mid-run by the kill and interrupt tests: 96,600 rows (about 0.6 s of CPU), which those
  # runs evaluate in 387 chunks of 250 rows with a 20 ms pause after each (sweep_mpi.sh), about
  # 4 s with 2 ranks on any machine: mpirun passes SIGINT on to the ranks only a second later. Its
  # reference table is made once, by cli.sweep.mpi.long_reference.
  string(REPLACE "NAME" "mpi_long" _mpi_long "${_mpi_system}")
  file(WRITE ${_mpi_dir}/long.yaml "${_mpi_long}  - {path: winch.drum_radius, values: {from: 0.005, to: 0.05, count: 150}}
  - {path: \"cables[*].inclination\", values: {from: 0, to: 80, step: 0.5}}
")
  macro(_vacts_mpi_test name timeout)
    add_test(NAME cli.sweep.mpi.${name}
             COMMAND bash ${_mpi_script} ${ARGN})
    set_tests_properties(cli.sweep.mpi.${name} PROPERTIES TIMEOUT ${timeout} LABELS mpi)
  endmacro()
  set(_mpiexec ${MPIEXEC_EXECUTABLE})
  set(_vacts $<TARGET_FILE:vacts>)
  _vacts_mpi_test(np2 60 identity ${_mpiexec} ${_vacts} ${_mpi_dir}/np2 ${_mpi_dir}/mixed.yaml 2 7)
  _vacts_mpi_test(np3 60 identity ${_mpiexec} ${_vacts} ${_mpi_dir}/np3 ${_mpi_dir}/mixed.yaml 3 13)
  _vacts_mpi_test(np2_certify 60 identity ${_mpiexec} ${_vacts} ${_mpi_dir}/np2_certify
                  ${_mpi_dir}/mixed.yaml 2 7 --certify)
  _vacts_mpi_test(shard 60 shard ${_mpiexec} ${_vacts} ${_mpi_dir}/shard ${_mpi_dir}/mixed.yaml 2 1/3)
  _vacts_mpi_test(refusal 60 refusal ${_mpiexec} ${_vacts} ${_mpi_dir}/refusal ${_mpi_dir}/mixed.yaml 2)
  _vacts_mpi_test(long_reference 90 reference ${_mpiexec} ${_vacts} ${_mpi_dir}/long_reference
                  ${_mpi_dir}/long.yaml)
  _vacts_mpi_test(resume_after_kill 90 kill ${_mpiexec} ${_vacts} ${_mpi_dir}/kill ${_mpi_dir}/long.yaml
                  2 3 ${_mpi_dir}/long_reference/table)
  _vacts_mpi_test(interrupt 90 interrupt ${_mpiexec} ${_vacts} ${_mpi_dir}/interrupt
                  ${_mpi_dir}/long.yaml 2 ${_mpi_dir}/long_reference/table)
  set_tests_properties(cli.sweep.mpi.long_reference PROPERTIES FIXTURES_SETUP sweep_mpi_long)
  set_tests_properties(cli.sweep.mpi.resume_after_kill cli.sweep.mpi.interrupt PROPERTIES
                       FIXTURES_REQUIRED sweep_mpi_long)
endif()
