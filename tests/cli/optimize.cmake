# `vacts optimize` end to end (docs/optimize.md): the paper's winch placement finds an optimum and
# writes optimum.json and history.csv; bad optimize sections are one-line errors with exit status 2.
set(_opt_out ${CMAKE_CURRENT_BINARY_DIR}/optimize-out)
set(_opt_study ${PROJECT_SOURCE_DIR}/studies/paper/winch_placement.yaml)

add_test(NAME cli.optimize.winch_placement
         COMMAND sh -c "rm -rf '${_opt_out}/wp' && \"$0\" optimize '${_opt_study}' --out '${_opt_out}/wp' && test -s '${_opt_out}/wp/optimum.json' && test -s '${_opt_out}/wp/history.csv' && grep -q '\"status\": \"optimal\"' '${_opt_out}/wp/optimum.json'; echo \"exit status $?\""
                 $<TARGET_FILE:vacts>)
set_tests_properties(cli.optimize.winch_placement PROPERTIES
  PASS_REGULAR_EXPRESSION "optimize winch_placement: optimal.*exit status 0")

# A study without an optimize: section.
add_test(NAME cli.optimize.no_section
         COMMAND sh -c "\"$0\" optimize '${PROJECT_SOURCE_DIR}/studies/paper/corridor.yaml' --out '${_opt_out}/none' 2>&1; echo \"exit status $?\""
                 $<TARGET_FILE:vacts>)
set_tests_properties(cli.optimize.no_section PROPERTIES
  PASS_REGULAR_EXPRESSION "corridor.yaml(:[0-9]+:[0-9]+)?: optimize: the study has no 'optimize:' section.*exit status 2")

# Bad sections, written at configure time: each must name file:line:column and the path.
set(_opt_bad_dir ${CMAKE_CURRENT_BINARY_DIR}/optimize-bad)
file(READ ${_opt_study} _opt_text)
string(REGEX REPLACE "optimize:.*" "" _opt_system "${_opt_text}")
set(_opt_cases
    "vector_path|  variables:\n    - {path: winch.mount.offset, lower: -0.05, upper: 0.05}\n|optimize.variables\\[0\\].path: 'winch.mount.offset' is a 3-vector"
    "bounds_order|  variables:\n    - {path: winch.drum_radius, lower: 0.03, upper: 0.01}\n|optimize.variables\\[0\\].upper: expected upper > lower"
    "unknown_key|  variables:\n    - {path: winch.drum_radius, lower: 0.01, upper: 0.03}\n  ipopt: {tolerance: 1e-6}\n|optimize.ipopt[.a-z]*: unknown key 'tolerance'"
    "bad_quantity|  variables:\n    - {path: winch.drum_radius, lower: 0.01, upper: 0.03}\n  constraints:\n    bounds:\n      - {quantity: \"cables[7].tension_max\", min: 1}\n|optimize.constraints.bounds\\[0\\].quantity: index 7 out of range"
    "bad_algorithm|  variables:\n    - {path: winch.drum_radius, lower: 0.01, upper: 0.03}\n  global: {algorithm: genetic}\n|optimize.global.algorithm")
foreach(_case IN LISTS _opt_cases)
  string(REPLACE "|" ";" _parts "${_case}")
  list(GET _parts 0 _name)
  list(GET _parts 1 _section)
  list(GET _parts 2 _expect)
  string(REPLACE "\\n" "\n" _section "${_section}")
  file(WRITE ${_opt_bad_dir}/${_name}.yaml "${_opt_system}optimize:\n${_section}")
  add_test(NAME cli.optimize.bad.${_name}
           COMMAND sh -c "\"$0\" optimize '${_opt_bad_dir}/${_name}.yaml' --out '${_opt_out}/bad' 2>&1; echo \"exit status $?\""
                   $<TARGET_FILE:vacts>)
  set_tests_properties(cli.optimize.bad.${_name} PROPERTIES
    PASS_REGULAR_EXPRESSION "${_name}.yaml:[0-9]+:[0-9]+: ${_expect}.*exit status 2")
endforeach()
