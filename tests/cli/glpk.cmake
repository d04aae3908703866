# GLPK is the reference LP solver of the wrench tests (thrust space, capacity margin). It is linked
# to the test program only, never to the library. Included after the test targets exist.
find_library(GLPK_LIBRARY glpk)
find_path(GLPK_INCLUDE_DIR glpk.h)
if(TARGET wrench_test AND GLPK_LIBRARY AND GLPK_INCLUDE_DIR)
  target_include_directories(wrench_test PRIVATE ${GLPK_INCLUDE_DIR})
  target_link_libraries(wrench_test PRIVATE ${GLPK_LIBRARY})
  target_compile_definitions(wrench_test PRIVATE VACTS_HAVE_GLPK=1)
endif()
