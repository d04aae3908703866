# The FlyCrane studies (studies/flycrane/: three quadrotors holding two cables each, placed by
# `position`, docs/model.md §10b): check, analyze (ACTS and VACTS) and a small sweep of heights.
# polygon_rays 8 in the studies keeps them quick even where W_a is a hull of the Minkowski sum.
set(_fly ${PROJECT_SOURCE_DIR}/studies/flycrane)
set(_fly_out ${CMAKE_CURRENT_BINARY_DIR}/cli_flycrane)
foreach(_name flycrane_acts flycrane)
  add_test(NAME cli.flycrane.check.${_name} COMMAND vacts check ${_fly}/${_name}.yaml)
  set_tests_properties(cli.flycrane.check.${_name} PROPERTIES PASS_REGULAR_EXPRESSION
                       "n = 3 quadrotors, m = 6 cables")
  add_test(NAME cli.flycrane.analyze.${_name}
    COMMAND sh -c "\"$1\" analyze \"$2\" --json | /usr/bin/python3 -c '
import json, sys
d = json.load(sys.stdin)
assert d[\"status\"] == \"ok\", d[\"status\"]
assert d[\"capacity_margin\"] > 0, d[\"capacity_margin\"]
assert d[\"wrench_set\"][\"dimension\"] == 6
assert d[\"conventions\"][\"polygon_rays\"] == 64
assert len(d[\"cables\"]) == 6 and len(d[\"quadrotors\"]) == 3
assert all(c[\"certified\"] is True for c in d[\"cables\"])  # every polygon ray (§11)
assert d[\"conventions\"][\"certified_tension_polygons\"] is True
print(\"flycrane analyze ok\", d[\"capacity_margin\"])
'" sh $<TARGET_FILE:vacts> ${_fly}/${_name}.yaml)
  set_tests_properties(cli.flycrane.analyze.${_name} PROPERTIES
                       PASS_REGULAR_EXPRESSION "flycrane analyze ok")
endforeach()
add_test(NAME cli.flycrane.sweep
  COMMAND sh -c "rm -rf \"$2\" && \"$1\" sweep \"$3\" --out \"$2\" --threads 2 --no-progress &&
/usr/bin/python3 -c '
import csv, json, sys
rows = list(csv.DictReader(open(sys.argv[1] + \"/results.csv\")))
assert len(rows) == 3, len(rows)
assert [r[\"status\"] for r in rows] == [\"ok\"] * 3, [r[\"status\"] for r in rows]
assert [float(r[\"quadrotors[*].position[2]\"]) for r in rows] == [0.6, 1.0, 1.4]
j = json.load(open(sys.argv[1] + \"/results.json\"))
assert j[\"conventions\"][\"polygon_rays\"] == 64
assert j[\"resolved\"][\"analysis\"][\"polygon_rays\"] == 64
assert j[\"conventions\"][\"certified_tension_polygons\"] is False  # not asked
print(\"flycrane sweep ok\")
' \"$2\"" sh $<TARGET_FILE:vacts> ${_fly_out}/height ${_fly}/flycrane_height.yaml)
set_tests_properties(cli.flycrane.sweep PROPERTIES PASS_REGULAR_EXPRESSION "flycrane sweep ok")
# What a sweep says it proves (docs/model.md §11 "Polygons"): the polygons certified with
# --certify (every certified_<i> 1, the same values as without), not without.
add_test(NAME cli.flycrane.sweep_certify_says
  COMMAND sh -c "rm -rf \"$2\" && \"$1\" sweep \"$3\" --certify --out \"$2\" --no-progress &&
/usr/bin/python3 -c '
import csv, json, sys
rows = list(csv.DictReader(open(sys.argv[1] + \"/results.csv\")))
assert len(rows) == 3
assert all(r[\"certified_%d\" % i] == \"1\" for r in rows for i in range(6)), rows
j = json.load(open(sys.argv[1] + \"/results.json\"))
assert j[\"conventions\"][\"certified_tension_polygons\"] is True
assert j[\"rows\"][\"uncertified\"] == 0
print(\"flycrane certified sweep ok\")
' \"$2\"" sh $<TARGET_FILE:vacts> ${_fly_out}/height_c ${_fly}/flycrane_height.yaml)
set_tests_properties(cli.flycrane.sweep_certify_says PROPERTIES PASS_REGULAR_EXPRESSION
  "results.csv\ntension polygons certified\nflycrane certified sweep ok")
add_test(NAME cli.flycrane.sweep_says
         COMMAND vacts sweep ${_fly}/flycrane_height.yaml --out ${_fly_out}/height_u --no-progress)
set_tests_properties(cli.flycrane.sweep_says PROPERTIES PASS_REGULAR_EXPRESSION
  "results.csv\ntension polygons not certified \\(sampled; --certify proves them, docs/model.md §11\\)\n$")
# Refused before any work, exit 2 with file:line (the messages: tests/data/bad/expected.tsv).
foreach(_bad open_pair polygon_rays_small)
  add_test(NAME cli.flycrane.analyze_refuses.${_bad}
    COMMAND sh -c "\"$1\" analyze \"$2\"; test $? -eq 2" sh $<TARGET_FILE:vacts>
            ${PROJECT_SOURCE_DIR}/tests/data/bad/${_bad}.yaml)
endforeach()
# A sweep row that opens a given pair is an `error` row naming the pair (not a refused study).
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/flycrane_open_row.yaml
"vacts: 1
name: open_row
system:
  quadrotor: {mass: 1.05, arm_length: 0.125, k_f: 3.55e-6, k_m: 5.4e-8, thrust_max: 6}
  payload: {mass: 1.0}
  cables:
    - {quadrotor: 0, azimuth: 0, inclination: 30}
    - {quadrotor: 0, azimuth: 0, inclination: 30}
    - {quadrotor: 1, azimuth: 180, inclination: 40}
analysis: {polygon_rays: 8}
sweep:
  - {path: \"cables[1].length\", values: [1, 1.5]}
")
add_test(NAME cli.flycrane.sweep_open_row
  COMMAND sh -c "rm -rf \"$2\"; \"$1\" sweep \"$3\" --out \"$2\" --threads 1 --no-progress;
/usr/bin/python3 -c '
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1] + \"/results.csv\")))
assert len(rows) == 2, len(rows)
assert not rows[0][\"status\"].startswith(\"error\"), rows[0]
s = rows[1][\"status\"]
assert s.startswith(\"error\") and \"cables 0 and 1 of quadrotor 0 do not meet\" in s, rows[1]
print(\"open row ok\")
' \"$2\"" sh $<TARGET_FILE:vacts> ${_fly_out}/open_row ${CMAKE_CURRENT_BINARY_DIR}/flycrane_open_row.yaml)
set_tests_properties(cli.flycrane.sweep_open_row PROPERTIES PASS_REGULAR_EXPRESSION "open row ok")
# A system with both kinds: the intervals and the polygon certified (the error row makes the
# exit status 1; the regular expression alone decides).
add_test(NAME cli.flycrane.sweep_mixed_says
         COMMAND vacts sweep ${CMAKE_CURRENT_BINARY_DIR}/flycrane_open_row.yaml --certify
                 --out ${_fly_out}/open_row_c --threads 1 --no-progress)
set_tests_properties(cli.flycrane.sweep_mixed_says PROPERTIES PASS_REGULAR_EXPRESSION
  "results.csv\ntension intervals and polygons certified\n$")
# Rows that certification corrects (docs/model.md §11 "Polygons"): the FlyCrane with f_min raised,
# whose thin tension spaces the polygon's grid calls empty. The certified table differs from the
# uncertified one in exactly rows.corrected rows, each `infeasible` there and `ok` here with its
# polygon certified; the shards' counts add up to it in `merge`.
file(READ ${_fly}/flycrane.yaml _fly_text)
string(REPLACE "name: flycrane" "name: fmin" _fly_text "${_fly_text}")
string(REPLACE "analysis: {polygon_rays: 64}"
       "analysis: {polygon_rays: 8}\nsweep:\n  - {path: quadrotor.thrust_min, values: {from: 3.0, to: 5.9, count: 30}}"
       _fly_text "${_fly_text}")
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/flycrane_fmin.yaml "${_fly_text}")
add_test(NAME cli.flycrane.sweep_corrected
  COMMAND sh -c "rm -rf \"$2\" && mkdir -p \"$2\" &&
\"$1\" sweep \"$3\" --out \"$2/u\" --no-progress > /dev/null &&
\"$1\" sweep \"$3\" --certify --out \"$2/c\" --no-progress &&
\"$1\" sweep \"$3\" --certify --shard 0/2 --out \"$2/s0\" --no-progress > /dev/null &&
\"$1\" sweep \"$3\" --certify --shard 1/2 --out \"$2/s1\" --no-progress > /dev/null &&
\"$1\" merge \"$2/s0\" \"$2/s1\" --out \"$2/m\" > /dev/null &&
/usr/bin/python3 -c '
import csv, json, sys
d = sys.argv[1]
u = list(csv.DictReader(open(d + \"/u/results.csv\")))
c = list(csv.DictReader(open(d + \"/c/results.csv\")))
j = json.load(open(d + \"/c/results.json\"))
assert len(u) == len(c) == 30
differ = [k for k, (a, b) in enumerate(zip(u, c)) if any(a[f] != b[f] for f in a)]
assert differ and len(differ) == j[\"rows\"][\"corrected\"], (differ, j[\"rows\"])
for k in differ:
    assert u[k][\"status\"] == \"infeasible\" and c[k][\"status\"] == \"ok\", (u[k], c[k])
    assert all(c[k][\"certified_%d\" % i] == \"1\" for i in range(6)), c[k]
assert j[\"rows\"][\"uncertified\"] == 0
m = json.load(open(d + \"/m/results.json\"))
assert m[\"rows\"][\"corrected\"] == j[\"rows\"][\"corrected\"], m[\"rows\"]
assert open(d + \"/m/results.csv\").read() == open(d + \"/c/results.csv\").read()
assert \"corrected\" not in json.load(open(d + \"/u/results.json\"))[\"rows\"]
print(\"corrected rows ok\", len(differ))
' \"$2\"" sh $<TARGET_FILE:vacts> ${_fly_out}/fmin ${CMAKE_CURRENT_BINARY_DIR}/flycrane_fmin.yaml)
set_tests_properties(cli.flycrane.sweep_corrected PROPERTIES PASS_REGULAR_EXPRESSION
  "tension polygons certified; [0-9]+ rows corrected \\(what the uncertified search missed, rows.corrected\\)\ncorrected rows ok [0-9]+")
# `analyze` (always certified) of that FlyCrane at f_min 4.5 N: ok, every cable certified and
# marked corrected (the uncertified search calls it infeasible), said below the cables table.
string(REPLACE "thrust_max: 6.0}" "thrust_max: 6.0, thrust_min: 4.5}" _fly45 "${_fly_text}")
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/flycrane_fmin45.yaml "${_fly45}")
add_test(NAME cli.flycrane.analyze_corrected
  COMMAND sh -c "\"$1\" analyze \"$2\" | grep -q \"^  (corrected: for 6 cables\" &&
\"$1\" analyze \"$2\" --json | /usr/bin/python3 -c '
import json, sys
d = json.load(sys.stdin)
assert d[\"status\"] == \"ok\", d[\"status\"]
assert all(c[\"certified\"] is True and c[\"corrected\"] is True for c in d[\"cables\"]), d[\"cables\"]
print(\"analyze corrected ok\")
'" sh $<TARGET_FILE:vacts> ${CMAKE_CURRENT_BINARY_DIR}/flycrane_fmin45.yaml)
set_tests_properties(cli.flycrane.analyze_corrected PROPERTIES PASS_REGULAR_EXPRESSION
                     "analyze corrected ok")
