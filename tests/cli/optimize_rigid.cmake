# `vacts optimize` on a rigid payload held by six quadrotors (6-D smooth formulation, docs/model.md
# §12a): it converges (exit 0) and its optimum is never worse than the best row of a dense sweep of
# the same variables (`vacts sweep` of the same file), to 1e-6 N: 1 variable (7001 inclinations,
# 0.01 deg apart) and 2 variables (101 attachment heights x 701 inclinations).
set(_rig_out ${CMAKE_CURRENT_BINARY_DIR}/optimize-rigid-out)
foreach(_rig six_quadrotors_optimize six_quadrotors_optimize_2d)
  set(_rig_study ${PROJECT_SOURCE_DIR}/studies/rigid/${_rig}.yaml)
  add_test(NAME cli.optimize.rigid.${_rig}
           COMMAND sh -c "rm -rf '${_rig_out}/${_rig}' && \"$0\" optimize '${_rig_study}' --out '${_rig_out}/${_rig}/opt' && \"$0\" sweep '${_rig_study}' --out '${_rig_out}/${_rig}/grid' >/dev/null && /usr/bin/python3 -c \"import csv, json, sys; o = json.load(open(sys.argv[1])); g = max(float(r['capacity_margin']) for r in csv.DictReader(open(sys.argv[2])) if r['status'] == 'ok'); print('optimum %.12f N, grid best %.12f N' % (o['capacity_margin'], g)); sys.exit(0 if o['status'] == 'optimal' and o['capacity_margin'] >= g - 1e-6 else 1)\" '${_rig_out}/${_rig}/opt/optimum.json' '${_rig_out}/${_rig}/grid/results.csv'; echo \"exit status $?\""
                   $<TARGET_FILE:vacts>)
  set_tests_properties(cli.optimize.rigid.${_rig} PROPERTIES
    PASS_REGULAR_EXPRESSION "optimize ${_rig}: optimal.*optimum [0-9.]+ N, grid best [0-9.]+ N.*exit status 0"
    FAIL_REGULAR_EXPRESSION "exit status [1-9]")
endforeach()
