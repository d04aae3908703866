# The Python module `vacts` (docs/model.md §15): the extension vacts._vacts (pybind11, linking the
# static area libraries, so the module needs no libvacts at run time) and the pure-Python package
# python/vacts/, both placed in build/python/vacts/ so that PYTHONPATH=build/python imports it.
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 2.10 CONFIG REQUIRED)
# NO_EXTRAS: no link-time optimisation of the module (it only marshals text; LTO cost CI time).
pybind11_add_module(vacts_python MODULE NO_EXTRAS src/module.cpp)
target_link_libraries(vacts_python PRIVATE vacts::vacts)
target_compile_options(vacts_python PRIVATE -Wall -Wextra)
set(VACTS_PYTHON_DIR ${PROJECT_BINARY_DIR}/python/vacts)
set_target_properties(vacts_python PROPERTIES OUTPUT_NAME _vacts
                                              LIBRARY_OUTPUT_DIRECTORY ${VACTS_PYTHON_DIR})
file(GLOB VACTS_PYTHON_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/vacts/*.py)
foreach(f IN LISTS VACTS_PYTHON_FILES)
  get_filename_component(n ${f} NAME)
  configure_file(${f} ${VACTS_PYTHON_DIR}/${n} COPYONLY)
endforeach()

# Installed into the interpreter's platform directory below the prefix
# (lib/python3/dist-packages on Debian, which python3 finds for the prefix /usr).
if(NOT DEFINED VACTS_PYTHON_INSTALL_DIR)
  if(Python_SITEARCH MATCHES "/dist-packages$")
    set(VACTS_PYTHON_INSTALL_DIR lib/python3/dist-packages)
  else()
    set(VACTS_PYTHON_INSTALL_DIR
        lib/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/site-packages)
  endif()
endif()
install(TARGETS vacts_python LIBRARY DESTINATION ${VACTS_PYTHON_INSTALL_DIR}/vacts
        COMPONENT python)
install(FILES ${VACTS_PYTHON_FILES} DESTINATION ${VACTS_PYTHON_INSTALL_DIR}/vacts
        COMPONENT python)

if(VACTS_TESTS)
  # pytest: python/tests (the module against the program) and the examples (examples/python).
  add_test(NAME python_module
           COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider
                   ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set_tests_properties(python_module PROPERTIES LABELS python
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;VACTS_EXE=$<TARGET_FILE:vacts>;VACTS_SOURCE_DIR=${PROJECT_SOURCE_DIR};MPLBACKEND=Agg")
endif()
