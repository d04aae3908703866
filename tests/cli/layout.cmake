# The layout rules of docs/architecture.md that a grep can check (scripts/check_layout.sh): no
# algorithm area includes yaml-cpp, nlohmann or vacts/study/ headers, no source file has over 700
# lines, no file names a path outside the repository. Known offenders are listed in the script.
add_test(NAME layout COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/check_layout.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(layout PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 120)
