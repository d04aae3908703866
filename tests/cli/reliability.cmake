# Hostile study files through the real program (docs/reliability.md): `vacts check` on every
# hand-written fuzz seed and every kept fuzz regression must end with status 0 (a valid study) or 2
# (bad input, one line on stderr), within the timeout: never a crash (a signal), a hang, or the
# status 1 of an unexpected internal error.
file(GLOB VACTS_HOSTILE_STUDIES CONFIGURE_DEPENDS
     ${PROJECT_SOURCE_DIR}/fuzz/seeds/load/*
     ${PROJECT_SOURCE_DIR}/tests/data/fuzz-regressions/load/*)
foreach(hostile IN LISTS VACTS_HOSTILE_STUDIES)
  get_filename_component(hostile_name ${hostile} NAME)
  add_test(NAME reliability.check.${hostile_name}
           COMMAND /bin/sh -c
                   "\"$0\" check \"$1\" 2>\"$2\"; rc=$?; lines=$(wc -l <\"$2\"); \
[ $rc -eq 0 ] || { [ $rc -eq 2 ] && [ $lines -eq 1 ]; } || { echo \"exit $rc, $lines stderr lines\"; cat \"$2\"; exit 1; }"
                   $<TARGET_FILE:vacts> ${hostile}
                   ${CMAKE_CURRENT_BINARY_DIR}/reliability.check.${hostile_name}.err)
  set_tests_properties(reliability.check.${hostile_name} PROPERTIES TIMEOUT 30 LABELS cli)
endforeach()
