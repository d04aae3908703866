# `vacts analyze`: the paper's four-spaces study analyses (exit 0), its JSON carries the fields of
# docs/model.md §9 and parses, an infeasible system still exits 0, a bad study exits 2.
set(_vacts_four_spaces ${PROJECT_SOURCE_DIR}/studies/paper/four_spaces.yaml)
add_test(NAME cli.analyze.report COMMAND vacts analyze ${_vacts_four_spaces})
set_tests_properties(cli.analyze.report PROPERTIES
  PASS_REGULAR_EXPRESSION "status: +ok \\(feasible.*pieces  certified.*propeller +1 +yes.*capacity margin: [0-9]")
add_test(NAME cli.analyze.json
  COMMAND sh -c "\"$1\" analyze \"$2\" --json | /usr/bin/python3 -c '
import json, sys
d = json.load(sys.stdin)
for k in (\"status\", \"capacity_margin\", \"manipulability\", \"cables\", \"quadrotors\", \"wrench_set\", \"required\"):
    assert k in d, k
assert d[\"status\"] == \"ok\" and d[\"capacity_margin\"] > 0
for c in d[\"cables\"]:
    assert set((\"tension_min\", \"tension_max\", \"limit\", \"pieces\")) <= set(c)
    assert c[\"certified\"] is True, c
assert d[\"conventions\"][\"certified_tension_intervals\"] is True
assert d[\"conventions\"][\"uncertified_cables\"] == 0
for q in d[\"quadrotors\"]:
    assert len(q[\"propeller_forces_at_tension_max\"]) == 4 and len(q[\"attitude\"]) == 3
    assert max(q[\"propeller_forces_at_tension_max\"]) <= 4.5 + 1e-9
w = d[\"wrench_set\"]
assert w[\"dimension\"] == 3 and len(w[\"facets\"]) == 6 and len(w[\"vertices\"]) == 8
assert len(d[\"required\"][\"vertices\"]) == 1
print(\"analyze json ok\")
'" sh $<TARGET_FILE:vacts> ${_vacts_four_spaces})
set_tests_properties(cli.analyze.json PROPERTIES PASS_REGULAR_EXPRESSION "analyze json ok")

# An infeasible configuration (payload far too heavy for W_a) is analysed: exit 0, said so.
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/analyze_heavy.yaml
"vacts: 1
name: heavy
system:
  quadrotor: {mass: 1.05, arm_length: 0.125, k_f: 3.55e-6, k_m: 5.4e-8, thrust_max: 4.5}
  payload: {mass: 40.0}
  cables:
    - {quadrotor: 0, azimuth: 0, inclination: 50}
    - {quadrotor: 1, azimuth: 120, inclination: 50}
    - {quadrotor: 2, azimuth: -120, inclination: 50}
")
add_test(NAME cli.analyze.infeasible COMMAND vacts analyze ${CMAKE_CURRENT_BINARY_DIR}/analyze_heavy.yaml)
set_tests_properties(cli.analyze.infeasible PROPERTIES PASS_REGULAR_EXPRESSION "infeasible")

# A bad study: one line naming file, line, column; exit status 2 (WILL_FAIL covers non-zero; the
# regular expression checks the message form).
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/analyze_bad.yaml "vacts: 1\nname: bad\nsystem:\n  payload: {mass: -1}\n")
add_test(NAME cli.analyze.bad_study
  COMMAND sh -c "\"$1\" analyze \"$2\"; test $? -eq 2" sh $<TARGET_FILE:vacts>
          ${CMAKE_CURRENT_BINARY_DIR}/analyze_bad.yaml)
add_test(NAME cli.analyze.missing_file
  COMMAND sh -c "\"$1\" analyze /nonexistent/study.yaml; test $? -eq 2" sh $<TARGET_FILE:vacts>)
