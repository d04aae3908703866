# The examples are run by the tests: examples/cpp against an install prefix in build/
# (examples/cpp_example.cmake), examples/python by pytest (python/tests/test_examples.py).
# Not in the sanitizer build: its libraries need -fsanitize at the consumer's link, which the
# installed package does not ask for.
if(VACTS_TESTS AND NOT VACTS_SANITIZE)
  add_test(NAME example_cpp_find_package
           COMMAND ${CMAKE_COMMAND} -DBINARY_DIR=${PROJECT_BINARY_DIR}
                   -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DVACTS=$<TARGET_FILE:vacts>
                   -DGENERATOR=${CMAKE_GENERATOR} -DCXX=${CMAKE_CXX_COMPILER}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/cpp_example.cmake)
  # Installs the tree: nothing else may run install steps at the same time.
  set_tests_properties(example_cpp_find_package PROPERTIES LABELS example RUN_SERIAL TRUE
                       TIMEOUT 300)
endif()

# The Debian package (scripts/check_deb.sh without its examples/cpp step, which the test above
# covers): content, dependencies, and the program and the module run from its unpacked files.
find_program(VACTS_DPKG_DEB dpkg-deb)
find_program(VACTS_DPKG_SHLIBDEPS dpkg-shlibdeps)
if(VACTS_TESTS AND NOT VACTS_SANITIZE AND VACTS_PYTHON AND VACTS_DPKG_DEB AND VACTS_DPKG_SHLIBDEPS)
  add_test(NAME package_deb COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/check_deb.sh)
  set_tests_properties(package_deb PROPERTIES LABELS package RUN_SERIAL TRUE TIMEOUT 300
                       ENVIRONMENT "VACTS_DEB_QUICK=1;VACTS_BUILD=${PROJECT_BINARY_DIR}")
endif()
