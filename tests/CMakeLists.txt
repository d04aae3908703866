find_package(GTest REQUIRED)
include(GoogleTest)

# Shared test helpers (finite-difference checker, temporary folders, reference tables).
file(GLOB VACTS_TEST_SUPPORT CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/support/*.cpp)
add_library(vacts_test_support STATIC ${VACTS_TEST_SUPPORT})
target_include_directories(vacts_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(vacts_test_support PUBLIC vacts::core GTest::gtest)
target_compile_definitions(vacts_test_support PUBLIC
  VACTS_SOURCE_DIR="${PROJECT_SOURCE_DIR}" VACTS_BINARY_DIR="${PROJECT_BINARY_DIR}"
  VACTS_EXECUTABLE="$<TARGET_FILE:vacts>")

# One GoogleTest program per area: tests/<area>_test.cpp.
file(GLOB VACTS_TEST_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
foreach(test_file IN LISTS VACTS_TEST_FILES)
  get_filename_component(test_name ${test_file} NAME_WE)
  add_executable(${test_name} ${test_file})
  target_link_libraries(${test_name} PRIVATE vacts_test_support GTest::gtest_main)
  add_dependencies(${test_name} vacts)
  gtest_discover_tests(${test_name} DISCOVERY_TIMEOUT 60
                       PROPERTIES LABELS unit ENVIRONMENT "VACTS_TEST=1")
endforeach()

# Command-line tests registered with CTest: tests/cli/*.cmake (each uses $<TARGET_FILE:vacts>).
file(GLOB VACTS_CLI_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cmake)
foreach(cli_test IN LISTS VACTS_CLI_TESTS)
  include(${cli_test})
endforeach()
