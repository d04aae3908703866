# CLI tests of `vacts check` (the study area). Included by tests/CMakeLists.txt; the same file runs
# in script mode (cmake -P) as the checker of one bad study: exit status 2 and exactly one line on
# stderr, "FILE:LINE:COLUMN: PATH: MESSAGE", with the location and path of tests/data/bad/expected.tsv.
if(CMAKE_SCRIPT_MODE_FILE)
  if(DEFINED BIG)
    # A 20 MiB study generated at test time (not committed): refused before parsing.
    string(REPEAT "#" 1023 _line)
    string(REPEAT "${_line}\n" 1024 _mib)
    file(WRITE "${STUDY}" "vacts: 1\n")
    foreach(_k RANGE 1 20)
      file(APPEND "${STUDY}" "${_mib}")
    endforeach()
  endif()
  execute_process(COMMAND "${VACTS}" check "${STUDY}" RESULT_VARIABLE _rc OUTPUT_VARIABLE _out
                  ERROR_VARIABLE _err)
  if(DEFINED BIG)
    file(REMOVE "${STUDY}")
  endif()
  if(NOT _rc EQUAL 2)
    message(FATAL_ERROR "expected exit status 2, got ${_rc}; stderr: ${_err}")
  endif()
  string(REGEX REPLACE "\n$" "" _line1 "${_err}")
  if(_line1 MATCHES "\n" OR _line1 STREQUAL "")
    message(FATAL_ERROR "expected exactly one line on stderr, got: [${_err}]")
  endif()
  if(NOT "${PATH}" STREQUAL "")
    set(_where "${STUDY}:${LINE}:${COLUMN}: ${PATH}: ")
  else()
    set(_where "${STUDY}:${LINE}:${COLUMN}: (document): ")
  endif()
  string(FIND "${_line1}" "${_where}" _at)
  if(NOT _at EQUAL 0)
    message(FATAL_ERROR "expected the line to start with [${_where}], got [${_line1}]")
  endif()
  string(FIND "${_line1}" "${FRAGMENT}" _frag)
  if(_frag EQUAL -1)
    message(FATAL_ERROR "expected [${FRAGMENT}] in [${_line1}]")
  endif()
  if(NOT _out STREQUAL "")
    message(FATAL_ERROR "expected nothing on stdout, got [${_out}]")
  endif()
  return()
endif()

set(_study_data ${CMAKE_CURRENT_SOURCE_DIR}/data)
set(_study_script ${CMAKE_CURRENT_LIST_FILE})

# Every bad study of the table: status 2 and its one-line message.
# Rows become a CMake list, where ';' separates and '[' ... ']' groups: mask them first.
file(READ ${_study_data}/bad/expected.tsv _study_tsv)
string(REPLACE ";" "<SEMI>" _study_tsv "${_study_tsv}")
string(REPLACE "[" "<LB>" _study_tsv "${_study_tsv}")
string(REPLACE "]" "<RB>" _study_tsv "${_study_tsv}")
string(REPLACE "\n" ";" _study_rows "${_study_tsv}")
foreach(_row IN LISTS _study_rows)
  if(_row STREQUAL "")
    continue()
  endif()
  if(_row MATCHES "^#")
    continue()
  endif()
  # file, line, column, path, message fragment
  if(NOT _row MATCHES "^([^\t]+)\t([0-9]+)\t([0-9]+)\t([^\t]*)\t?(.*)$")
    message(FATAL_ERROR "tests/data/bad/expected.tsv: bad row [${_row}]")
  endif()
  set(_file "${CMAKE_MATCH_1}")
  set(_line "${CMAKE_MATCH_2}")
  set(_col "${CMAKE_MATCH_3}")
  set(_path "${CMAKE_MATCH_4}")
  set(_frag "${CMAKE_MATCH_5}")
  # A ';' would split the test's command line: keep the part of the message before it.
  string(FIND "${_frag}" "<SEMI>" _semi)
  if(_semi GREATER -1)
    string(SUBSTRING "${_frag}" 0 ${_semi} _frag)
  endif()
  foreach(_v _path _frag)
    string(REPLACE "<LB>" "[" ${_v} "${${_v}}")
    string(REPLACE "<RB>" "]" ${_v} "${${_v}}")
  endforeach()
  add_test(NAME cli.check.bad.${_file}
           COMMAND ${CMAKE_COMMAND} -DVACTS=$<TARGET_FILE:vacts> -DSTUDY=${_study_data}/bad/${_file}
                   "-DLINE=${_line}" "-DCOLUMN=${_col}" "-DPATH=${_path}" "-DFRAGMENT=${_frag}"
                   -P ${_study_script})
endforeach()

add_test(NAME cli.check.bad.twenty_mebibytes
         COMMAND ${CMAKE_COMMAND} -DVACTS=$<TARGET_FILE:vacts> -DBIG=1
                 -DSTUDY=${CMAKE_CURRENT_BINARY_DIR}/study_big_20mib.yaml -DLINE=1 -DCOLUMN=1
                 -DPATH= -DFRAGMENT=16777216 -P ${_study_script})

# Good studies: status 0, a summary naming the system; --json prints the resolved study.
file(GLOB _study_good ${_study_data}/good/*)
list(APPEND _study_good ${PROJECT_SOURCE_DIR}/studies/paper/case_study.yaml)
foreach(_good IN LISTS _study_good)
  get_filename_component(_name ${_good} NAME)
  add_test(NAME cli.check.good.${_name} COMMAND vacts check ${_good})
  set_tests_properties(cli.check.good.${_name} PROPERTIES PASS_REGULAR_EXPRESSION "sha256: +[0-9a-f]+")
  add_test(NAME cli.check.json.${_name} COMMAND vacts check --json ${_good})
  set_tests_properties(cli.check.json.${_name} PROPERTIES PASS_REGULAR_EXPRESSION "\"sha256\": \"[0-9a-f]+\"")
endforeach()
add_test(NAME cli.check.summary COMMAND vacts check ${_study_data}/good/vacts.yaml)
set_tests_properties(cli.check.summary PROPERTIES PASS_REGULAR_EXPRESSION
                     "VACTS.*n = 3 quadrotors, m = 3 cables.*winch.drum_radius: 5 values.*rows: +55")
# The work estimate of one analysis (wrench/minkowski.hpp): the case study's three segments in 3-D
# (hyperplane shifting, C(3, 2) subsets), and a quadrotor with two cables (one polygon, K = 64).
add_test(NAME cli.check.work.segments COMMAND vacts check ${_study_data}/good/vacts.yaml)
set_tests_properties(cli.check.work.segments PROPERTIES PASS_REGULAR_EXPRESSION
  "work: +3-D, 0 polygons, 3 segments, 3 candidate faces")
add_test(NAME cli.check.work.polygons COMMAND vacts check ${_study_data}/good/two_cables.yaml)
set_tests_properties(cli.check.work.polygons PROPERTIES PASS_REGULAR_EXPRESSION
  "work: +3-D, 1 polygons \\(K = 64\\), 1 segments, 66 candidate faces")
add_test(NAME cli.check.missing_argument COMMAND vacts check)
set_tests_properties(cli.check.missing_argument PROPERTIES WILL_FAIL TRUE)
add_test(NAME cli.check.help_text COMMAND vacts check --help)
set_tests_properties(cli.check.help_text PROPERTIES PASS_REGULAR_EXPRESSION "--json")
