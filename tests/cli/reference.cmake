# Issue #3: sweep tables of studies that are not among studies/paper match an independent
# computation row by row. Each study of tests/data/reference/ is swept by `vacts sweep`, then
# scripts/reference/compare.py recomputes its rows with the brute-force Python reference
# (scripts/reference/vacts_ref.py, numpy only) and compares them with stated tolerances
# (docs/results.md, "Independent reference"). Negative tests show that compare.py rejects a table
# that is wrong by 2e-9 N in one tension, 1e-8 N in the margin, one status or one limit.
set(VACTS_REF_PYTHON /usr/bin/python3 CACHE FILEPATH "Python 3 with numpy and yaml for the reference")
set(_ref_dir ${PROJECT_SOURCE_DIR}/scripts/reference)
set(_ref_out ${CMAKE_CURRENT_BINARY_DIR}/reference)
file(GLOB _ref_studies CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/tests/data/reference/*.yaml)

# name|study|compare options (a seeded sample of the paper's 7790-row table)
set(_ref_cases)
foreach(study IN LISTS _ref_studies)
  get_filename_component(_name ${study} NAME_WE)
  list(APPEND _ref_cases "${_name}|${study}|")
endforeach()
list(APPEND _ref_cases
     "paper_drum_radius|${PROJECT_SOURCE_DIR}/studies/paper/drum_radius.yaml|--sample 120 --seed 3")

foreach(case IN LISTS _ref_cases)
  string(REPLACE "|" ";" _parts "${case}")
  list(GET _parts 0 _name)
  list(GET _parts 1 _study)
  list(GET _parts 2 _opts)
  separate_arguments(_opts UNIX_COMMAND "${_opts}")
  add_test(NAME reference.sweep.${_name}
           COMMAND vacts sweep ${_study} --out ${_ref_out}/${_name} --threads 2 --no-progress)
  add_test(NAME reference.compare.${_name}
           COMMAND ${VACTS_REF_PYTHON} ${_ref_dir}/compare.py ${_study}
                   ${_ref_out}/${_name}/results.csv ${_opts})
  set_tests_properties(reference.sweep.${_name} PROPERTIES FIXTURES_SETUP ref_${_name}
                       LABELS "cli;reference" TIMEOUT 120)
  if(_name STREQUAL "fmin_cap")
    # Its error rows (thrust_min > thrust_max) make `vacts sweep` exit 1 by design (docs/sweep.md):
    # the test checks the row counts it prints instead of the exit status.
    set_tests_properties(reference.sweep.${_name} PROPERTIES
                         PASS_REGULAR_EXPRESSION "192 rows \\(ok 96, infeasible 72, error 24\\)")
  endif()
  set_tests_properties(reference.compare.${_name} PROPERTIES FIXTURES_REQUIRED ref_${_name}
                       LABELS "reference" TIMEOUT 120)
endforeach()

# Negative tests: one cell of the limits table changed; compare.py must exit 1 and name the cell.
set(_ref_limits ${PROJECT_SOURCE_DIR}/tests/data/reference/limits.yaml)
set(_ref_negative
    "tension_2e-9|--row 20 --column tension_max_1 --add=-2e-9"
    "tension_1e-6|--row 20 --column tension_max_1 --add 1e-6"
    "margin_1e-8|--row 20 --column capacity_margin --add 1e-8"
    "thrust_1e-8|--row 20 --column thrust_max_2 --add 1e-8"
    "manipulability_1e-8|--row 20 --column manipulability --scale 1.00000001"
    "status|--row 20 --column status --set infeasible"
    "limit_propeller|--row 20 --column limit_0 --set winch_torque"
    "limit_winch|--row 3 --column limit_1 --set propeller"
    "empty_T|--row 150 --column tension_max_0 --set 0.5"
    "axis_value|--row 20 --column cables[*].inclination --set 25.000001"
    "missing_row|--row 215 --column index --drop --expect 2 --mention 'index: expected rows 0..215 in order'"
    "bad_number|--row 20 --column tension_max_1 --set 4.2x --expect 2 --mention 'tension_max_1: expected a number'")
foreach(case IN LISTS _ref_negative)
  string(REPLACE "|" ";" _parts "${case}")
  list(GET _parts 0 _name)
  list(GET _parts 1 _opts)
  separate_arguments(_opts UNIX_COMMAND "${_opts}")
  add_test(NAME reference.negative.${_name}
           COMMAND ${VACTS_REF_PYTHON} ${_ref_dir}/expect_failure.py ${_ref_limits}
                   ${_ref_out}/limits/results.csv --out ${_ref_out}/limits_bad_${_name}.csv ${_opts}
                   --rows 3,20,150)
  set_tests_properties(reference.negative.${_name} PROPERTIES FIXTURES_REQUIRED ref_limits
                       LABELS "reference" TIMEOUT 120)
endforeach()

# The reference refuses what it does not implement instead of guessing (exit 2, one line).
foreach(_case IN ITEMS "shared_quadrotor|s_j = 2" "rigid_payload|point masses only")
  string(REPLACE "|" ";" _parts "${_case}")
  list(GET _parts 0 _name)
  list(GET _parts 1 _why)
  set(_study ${PROJECT_SOURCE_DIR}/tests/data/reference/unsupported/${_name}.yaml)
  add_test(NAME reference.refuses.${_name}
           COMMAND ${VACTS_REF_PYTHON} ${_ref_dir}/vacts_ref.py ${_study})
  add_test(NAME reference.refuses.${_name}_message
           COMMAND ${VACTS_REF_PYTHON} ${_ref_dir}/vacts_ref.py ${_study})
  set_tests_properties(reference.refuses.${_name} PROPERTIES WILL_FAIL TRUE
                       LABELS "reference" TIMEOUT 60)
  set_tests_properties(reference.refuses.${_name}_message PROPERTIES
                       PASS_REGULAR_EXPRESSION "unsupported by the reference: .*${_why}"
                       LABELS "reference" TIMEOUT 60)
endforeach()
