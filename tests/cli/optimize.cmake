# `vacts optimize` end to end (docs/optimize.md): the paper's winch placement finds an optimum and
# writes optimum.json and history.csv; bad optimize sections are one-line errors with exit status 2.
set(_opt_out ${CMAKE_CURRENT_BINARY_DIR}/optimize-out)
set(_opt_study ${PROJECT_SOURCE_DIR}/studies/paper/winch_placement.yaml)

add_test(NAME cli.optimize.winch_placement
         COMMAND sh -c "rm -rf '${_opt_out}/wp' && \"$0\" optimize '${_opt_study}' --out '${_opt_out}/wp' && test -s '${_opt_out}/wp/optimum.json' && test -s '${_opt_out}/wp/history.csv' && grep -q '\"status\": \"optimal\"' '${_opt_out}/wp/optimum.json' && /usr/bin/python3 -c \"import json, sys; o = json.load(open(sys.argv[1])); f = [c for op in o['operating'] for c in op['analysis']['certified']]; print('certified', f.count(True), 'of', len(f)); sys.exit(0 if f and all(f) else 1)\" '${_opt_out}/wp/optimum.json'; echo \"exit status $?\""
                 $<TARGET_FILE:vacts>)
set_tests_properties(cli.optimize.winch_placement PROPERTIES
  PASS_REGULAR_EXPRESSION "optimize winch_placement: optimal.*certified [0-9]+ of [0-9]+.*exit status 0")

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

# Systems the smooth formulation does not cover go to the derivative-free path (docs/model.md
# §12b): the rigid six-quadrotor study converges (exit 0), says which method ran, and its optimum
# is at least the best row of a dense sweep of the same variable (0.5 deg steps), within 1e-6 N.
set(_opt_rigid ${PROJECT_SOURCE_DIR}/studies/optimize/rigid_six.yaml)
add_test(NAME cli.optimize.rigid_six
         COMMAND sh -c "rm -rf '${_opt_out}/r6' '${_opt_out}/r6s' && \"$0\" optimize '${_opt_rigid}' --out '${_opt_out}/r6' && \"$0\" sweep '${_opt_rigid}' --out '${_opt_out}/r6s' >/dev/null && /usr/bin/python3 -c \"import csv, json, sys; o = json.load(open(sys.argv[1])); g = max(float(r['capacity_margin']) for r in csv.DictReader(open(sys.argv[2])) if r['status'] == 'ok'); f = [c for op in o['operating'] for c in op['analysis']['certified']]; print('optimum', o['capacity_margin'], 'grid', g, 'method', o['method'], 'certified', f.count(True), 'of', len(f)); sys.exit(0 if o['capacity_margin'] >= g - 1e-6 and f and all(f) else 1)\" '${_opt_out}/r6/optimum.json' '${_opt_out}/r6s/results.csv'; echo \"exit status $?\""
                 $<TARGET_FILE:vacts>)
set_tests_properties(cli.optimize.rigid_six PROPERTIES
  PASS_REGULAR_EXPRESSION "optimize rigid_six: optimal.*method: nlopt direct_l \\+ sbplx.*optimum [0-9.]+ grid [0-9.]+ method nlopt.*exit status 0")

# FlyCrane-like height (quadrotors[*].position[2], s_j = 2, 6-D), on the Minkowski-facet path
add_test(NAME cli.optimize.flycrane_height
         COMMAND sh -c "rm -rf '${_opt_out}/fc' && \"$0\" optimize '${PROJECT_SOURCE_DIR}/studies/optimize/flycrane_height.yaml' --out '${_opt_out}/fc'; echo \"exit status $?\""
                 $<TARGET_FILE:vacts>)
set_tests_properties(cli.optimize.flycrane_height PROPERTIES
  PASS_REGULAR_EXPRESSION "optimize flycrane_height: optimal.*method: nlopt.*exit status 0")

# method: smooth asked of a rigid payload: a one-line error naming the key.
file(WRITE ${_opt_bad_dir}/smooth_rigid.yaml
     "vacts: 1\nname: smooth_rigid\nsystem:\n  quadrotor: {mass: 1.05, arm_length: 0.125, k_f: 3.55e-6, k_m: 5.4e-8, thrust_max: 4.5}\n  attach: [0, 0, -0.05]\n  payload: {type: rigid, mass: 1.0, inertia: [0.01, 0.01, 0.02], attachments: [[0.1, 0, 0], [-0.05, 0.0866, 0], [-0.05, -0.0866, 0]]}\n  cables:\n    - {quadrotor: 0, attachment: 0, azimuth: 20, inclination: 45}\n    - {quadrotor: 1, attachment: 1, azimuth: 140, inclination: 45}\n    - {quadrotor: 2, attachment: 2, azimuth: -100, inclination: 45}\noptimize:\n  variables: [{path: \"cables[*].inclination\", lower: 10, upper: 60}]\n  method: smooth\n")
add_test(NAME cli.optimize.bad.smooth_rigid
         COMMAND sh -c "\"$0\" optimize '${_opt_bad_dir}/smooth_rigid.yaml' --out '${_opt_out}/bad' 2>&1; echo \"exit status $?\""
                 $<TARGET_FILE:vacts>)
set_tests_properties(cli.optimize.bad.smooth_rigid PROPERTIES
  PASS_REGULAR_EXPRESSION "smooth_rigid.yaml:[0-9]+:[0-9]+: optimize.method: the smooth formulation does not cover this system: rigid payload.*exit status 2")

# analysis: {yaw: optimal} (docs/model.md §12b): the sweep adds yaw_0..yaw_2 after the default
# columns, and every row's margin is at least the same row at yaw 0 (inclination.yaml's rows at
# the same inclination), at most 1e-9 N below.
set(_yaw_py "import csv, sys; best = {r['cables[*].inclination']: r for r in csv.DictReader(open(sys.argv[1]))}; zero = {r['cables[*].inclination']: r for r in csv.DictReader(open(sys.argv[2]))}; f = lambda r: float(r['capacity_margin']); bad = [k for k in best if f(best[k]) < f(zero[k]) - 1e-9]; gain = max(f(best[k]) - f(zero[k]) for k in best if best[k]['status'] == 'ok'); print('rows', len(best), 'worse', len(bad), 'largest gain', gain); sys.exit(1 if bad or not len(best) == 41 else 0)")
add_test(NAME cli.sweep.yaw_optimal
         COMMAND sh -c "rm -rf '${_opt_out}/yaw' '${_opt_out}/yaw0' && \"$0\" sweep '${PROJECT_SOURCE_DIR}/studies/paper/yaw.yaml' --out '${_opt_out}/yaw' >/dev/null && \"$0\" sweep '${PROJECT_SOURCE_DIR}/studies/paper/inclination.yaml' --out '${_opt_out}/yaw0' >/dev/null && head -1 '${_opt_out}/yaw/results.csv' && /usr/bin/python3 -c \"${_yaw_py}\" '${_opt_out}/yaw/results.csv' '${_opt_out}/yaw0/results.csv'; echo \"exit status $?\""
                 $<TARGET_FILE:vacts>)
set_tests_properties(cli.sweep.yaw_optimal PROPERTIES
  PASS_REGULAR_EXPRESSION ",thrust_max_2,manipulability,yaw_0,yaw_1,yaw_2\nrows 41 worse 0 largest gain [0-9.e-]+\nexit status 0")

# A bad value of analysis.yaw is one line naming the key.
file(WRITE ${_opt_bad_dir}/bad_yaw.yaml "${_opt_system}analysis: {yaw: best}\n")
add_test(NAME cli.analyze.bad_yaw
         COMMAND sh -c "\"$0\" analyze '${_opt_bad_dir}/bad_yaw.yaml' 2>&1; echo \"exit status $?\""
                 $<TARGET_FILE:vacts>)
set_tests_properties(cli.analyze.bad_yaw PROPERTIES
  PASS_REGULAR_EXPRESSION "bad_yaw.yaml:[0-9]+:[0-9]+: analysis.yaw: .*exit status 2")
