# CTest example_cpp_find_package: `cmake --install` the build tree into BINARY_DIR/example-prefix,
# build examples/cpp against it with find_package(vacts) in a fresh tree, run it on the case study
# and check its capacity margin against `vacts analyze --json` (the same shortest round-trip text).
set(prefix ${BINARY_DIR}/example-prefix)
set(tree ${BINARY_DIR}/example-cpp)
file(REMOVE_RECURSE ${prefix} ${tree})
function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "failed (${rc}): ${ARGN}\n${out}\n${err}")
  endif()
  set(out "${out}" PARENT_SCOPE)
endfunction()
string(TIMESTAMP t0 "%s")
run(${CMAKE_COMMAND} --install ${BINARY_DIR} --prefix ${prefix})
# COMPONENTS study wrench: the packages of the sweep engine (oneTBB, MPI) and of the optimiser
# (NLopt) must not be needed: their find_package is made to fail.
run(${CMAKE_COMMAND} -S ${SOURCE_DIR}/examples/cpp -B ${tree} -G ${GENERATOR}
    -DCMAKE_CXX_COMPILER=${CXX} -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH=${prefix}
    -DCMAKE_DISABLE_FIND_PACKAGE_TBB=ON -DCMAKE_DISABLE_FIND_PACKAGE_NLopt=ON
    -DCMAKE_DISABLE_FIND_PACKAGE_MPI=ON)
run(${CMAKE_COMMAND} --build ${tree})
string(TIMESTAMP t1 "%s")
set(study ${SOURCE_DIR}/studies/paper/case_study.yaml)
run(${tree}/capacity_margin ${study})
set(printed "${out}")
run(${VACTS} analyze ${study} --json)
# The number's text as printed (string(JSON) would reformat it): nlohmann's shortest round-trip
# digits, as std::to_chars gives them for a margin that is neither integral nor tiny.
string(REGEX MATCH "\"capacity_margin\": ([^,\n]+)" _ "${out}")
set(margin "${CMAKE_MATCH_1}")
string(JSON name GET "${out}" name)
set(expected "${name}: ok, capacity margin ${margin}\n")
if(NOT printed STREQUAL expected)
  message(FATAL_ERROR "examples/cpp printed\n  ${printed}expected\n  ${expected}")
endif()
math(EXPR dt "${t1} - ${t0}")
message(STATUS "examples/cpp: installed, configured and built in ${dt} s; printed ${printed}")
